import { describe, expect, it } from 'vitest';
import { uploadedReadbacks } from '../../server/run/uploaded-readbacks.js';

const lengths = (...n: number[]) => n.map((storedByteLength) => ({ storedByteLength }));

describe('a readback call cut out of its one upload', () => {
  it('gives each readback its own bytes, in the order of the reply', () => {
    const parts = uploadedReadbacks(Buffer.from([1, 2, 3, 4, 5, 6]), lengths(2, 3, 1));
    expect(parts?.map((p) => [...p])).toEqual([[1, 2], [3, 4, 5], [6]]);
  });

  it('is null when the upload is shorter or longer than the readbacks it carries', () => {
    expect(uploadedReadbacks(Buffer.from([1, 2, 3]), lengths(2, 2))).toBeNull();
    expect(uploadedReadbacks(Buffer.from([1, 2, 3, 4, 5]), lengths(2, 2))).toBeNull();
  });

  it('is null when nothing was uploaded, and empty for a call that read nothing', () => {
    expect(uploadedReadbacks(undefined, lengths(1))).toBeNull();
    expect(uploadedReadbacks(Buffer.alloc(0), [])).toEqual([]);
  });
});
