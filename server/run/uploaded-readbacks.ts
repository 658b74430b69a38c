import type { PageReadback } from '../../schemas/page-protocol.js';

/** A readback call's upload cut into each readback's stored bytes, in the reply's order; null unless the lengths add up exactly. */
export function uploadedReadbacks(upload: Buffer | undefined, meta: readonly Pick<PageReadback, 'storedByteLength'>[]): Buffer[] | null {
  if (!upload || upload.byteLength !== meta.reduce((n, m) => n + m.storedByteLength, 0)) return null;
  let offset = 0;
  return meta.map((m) => {
    offset += m.storedByteLength;
    return upload.subarray(offset - m.storedByteLength, offset);
  });
}
