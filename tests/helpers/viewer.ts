import puppeteer, { type Browser } from 'puppeteer-core';
import { chromiumFlags } from '../../server/browser/chromium-flags.js';
import { configFromEnv } from '../../server/config.js';

/**
 * A headless Chromium that looks at the dashboard as a person would: the service's own Chromium, with
 * the flags a render job's has, but launched here, since no job runs in it and BrowserDriver's
 * pages, profile folders and restarts serve jobs only.
 */
export function launchViewer(): Promise<Browser> {
  return puppeteer.launch({
    executablePath: configFromEnv().chromePath,
    headless: true,
    args: chromiumFlags({ hardwareGpu: false, extra: [] }),
  });
}
