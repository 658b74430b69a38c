import http from 'node:http';
import net from 'node:net';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { cheapAuroraJob, postJson } from '../helpers/cheap-workload.js';
import { startService, type TestService } from '../helpers/service.js';

/**
 * Clients that misbehave: hundreds of event streams, some never read; bodies and headers that never
 * finish. An API tier without a worker: accepted jobs are stored, nothing renders.
 */
const STREAMS = 200;
const SLOW = 50;
const JOBS = 40;
const REQUEST_TIMEOUT_MS = 1500;

let svc: TestService;
beforeAll(async () => {
  svc = await startService({
    worker: false,
    rateLimitPerMinute: 0,
    maxEventLoopDelayMs: 0,
    queueCap: 1000,
    requestTimeoutMs: REQUEST_TIMEOUT_MS,
  });
});
afterAll(async () => svc?.close());

interface Stream {
  req: http.ClientRequest;
  res: http.IncomingMessage;
  text: () => string;
  ended: Promise<void>;
}

function openStream(base: string, read: boolean): Promise<Stream> {
  return new Promise((resolve, reject) => {
    const req = http.get(`${base}/v1/events`, (res) => {
      let text = '';
      const ended = new Promise<void>((r) => res.once('close', () => r()));
      if (read) res.on('data', (d: Buffer) => (text += d.toString()));
      else res.pause();
      resolve({ req, res, text: () => text, ended });
    });
    req.on('error', reject);
  });
}

/** Send `head` on a raw socket and never finish the request; resolve with what the server answered once it closed the socket. */
function neverFinish(base: string, head: string): Promise<string> {
  const { hostname, port } = new URL(base);
  return new Promise((resolve, reject) => {
    const socket = net.connect(Number(port), hostname, () => socket.write(head));
    let answer = '';
    socket.on('data', (d: Buffer) => (answer += d.toString()));
    socket.on('error', reject);
    socket.on('close', () => resolve(answer));
  });
}

describe('clients that hold the API', () => {
  it(`serves ${STREAMS} concurrent event streams (${SLOW} never read) without stalling POSTs and reads, and every reading stream hears every job`, async () => {
    const streams = await Promise.all(Array.from({ length: STREAMS }, (_, i) => openStream(svc.base, i >= SLOW)));
    expect(streams.every((s) => s.res.statusCode === 200)).toBe(true);
    const ids: string[] = [];
    for (let i = 0; i < JOBS; i++) {
      const res = await postJson(svc.base, { ...cheapAuroraJob(), seed: i });
      expect(res.status).toBe(202);
      ids.push(((await res.json()) as { jobId: string }).jobId);
      if (i % 10 === 0) expect((await fetch(`${svc.base}/healthz`)).status).toBe(200);
    }
    expect((await fetch(`${svc.base}/v1/jobs`)).status).toBe(200);
    const reading = streams.slice(SLOW);
    for (const deadline = Date.now() + 30_000; Date.now() < deadline && !reading.every((s) => ids.every((id) => s.text().includes(id))); )
      await new Promise((r) => setTimeout(r, 100));
    for (const s of reading) expect(ids.filter((id) => !s.text().includes(id))).toEqual([]);
    // Closing the service ends every stream instead of waiting on them (a reader that never reads cannot see its end).
    for (const s of streams.slice(0, SLOW)) s.res.resume();
    const closing = svc.close();
    await Promise.all(streams.map((s) => s.ended));
    await closing;
    svc = await startService({
      worker: false,
      rateLimitPerMinute: 0,
      maxEventLoopDelayMs: 0,
      queueCap: 1000,
      requestTimeoutMs: REQUEST_TIMEOUT_MS,
    });
  }, 60_000);

  it('answers 408 and closes the connection when a body or the headers never finish, and keeps serving others meanwhile', async () => {
    const body = neverFinish(
      svc.base,
      'POST /v1/workloads HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\nContent-Length: 100000\r\n\r\n{"id":',
    );
    const headers = neverFinish(svc.base, 'GET /healthz HTTP/1.1\r\nHost: localhost\r\nX-Slow: ');
    expect((await postJson(svc.base, cheapAuroraJob())).status).toBe(202);
    const [bodyAnswer, headersAnswer] = await Promise.all([body, headers]);
    expect(bodyAnswer).toMatch(/^HTTP\/1\.1 408 /);
    expect(headersAnswer).toMatch(/^HTTP\/1\.1 408 /);
    expect((await fetch(`${svc.base}/healthz`)).status).toBe(200);
  }, 30_000);
});
