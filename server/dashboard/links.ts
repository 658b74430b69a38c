/** Where the dashboard's pages point: the service's routes, or the files of a static report. */
export interface PageLinks {
  home: string;
  bundle(id: string): string;
  /** A workload's history page, where there is one. */
  workload(id: string): string | undefined;
  /** A file of a bundle (an image, say): a route of the service, or inlined as a data URI. */
  file(bundleId: string, path: string): string;
  archive(bundleId: string): string | undefined;
  compare(a: string, b: string): string | undefined;
}

const enc = encodeURIComponent;

export const SERVICE_LINKS: PageLinks = {
  home: '/',
  bundle: (id) => `/bundles/${enc(id)}`,
  workload: (id) => `/workloads/${enc(id)}`,
  file: (id, path) => `/v1/bundles/${enc(id)}/files/${path}`,
  archive: (id) => `/v1/bundles/${enc(id)}/archive`,
  compare: (a, b) => `/compare?a=${enc(a)}&b=${enc(b)}`,
};
