/**
 * Where a `readback` call's bytes arrive: one POST to `<ingest url>/<READBACK_UPLOAD>` whose body is
 * every readback's stored bytes, back to back in the order of the reply. One request per call, not
 * per view: at these sizes a request costs the browser and the driver more CPU than its bytes.
 * Free of zod, so the page imports it without the schemas.
 */
export const READBACK_UPLOAD = 'readbacks';
