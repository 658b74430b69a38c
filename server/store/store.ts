import { mkdirSync } from 'node:fs';
import path from 'node:path';
import Database from 'libsql';
import { BundleIndex } from './bundle-index.js';
import { JobTable } from './job-table.js';
import { migrate } from './schema.js';

/**
 * The embedded store: one SQLite file in the data folder holding the job table (the embedded queue)
 * and the bundle index; bundle folders live beside it on disk. One connection serves both, so a
 * job's success and its bundle's index row commit in one transaction.
 */
export class Store {
  readonly jobs: JobTable;
  readonly index: BundleIndex;
  private readonly db: Database.Database;

  /** `bundlesDir` may be a shared filesystem path that workers on other hosts write into. */
  constructor(
    readonly dataDir: string,
    bundlesDir = path.join(dataDir, 'bundles'),
  ) {
    mkdirSync(dataDir, { recursive: true });
    mkdirSync(bundlesDir, { recursive: true });
    this.db = new Database(path.join(dataDir, 'render-evidence.sqlite'));
    this.db.pragma('journal_mode = WAL');
    this.db.pragma('synchronous = FULL');
    // Another process on the same data folder waits for the write lock instead of failing.
    this.db.pragma('busy_timeout = 5000');
    migrate(this.db);
    this.index = new BundleIndex(this.db, bundlesDir);
    this.jobs = new JobTable(this.db, this.index);
  }

  close(): void {
    this.db.close();
  }
}
