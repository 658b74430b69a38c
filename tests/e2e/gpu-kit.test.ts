import { execFileSync, type SpawnSyncReturns, spawnSync } from 'node:child_process';
import { mkdir, mkdtemp, readdir, readFile, stat, symlink, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { CaptureSessionDocument, RendererInfo } from '../../schemas/bundle-files.js';
import { validateWithExportedSchema } from '../helpers/bundle-checks.js';
import { cheapAuroraJob } from '../helpers/cheap-workload.js';
import { runCli } from '../helpers/cli.js';

/**
 * What the launcher may use on the GPU machine: a shell, coreutils, tar, dpkg-deb and Python. No
 * node, no Chromium, and no xz either, so unpacking and packing go through Python's lzma.
 */
const TOOLS = [
  'bash',
  'sh',
  'env',
  'cat',
  'mkdir',
  'mktemp',
  'rm',
  'cp',
  'ls',
  'tee',
  'tr',
  'head',
  'dirname',
  'basename',
  'realpath',
  'stat',
  'split',
  'wc',
  'find',
  'xargs',
  'awk',
  'grep',
  'tar',
  'dpkg-deb',
  'ldconfig',
  'python3',
];
const SYSTEM_PATH = '/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin';
const SWIFTSHADER_ICD = process.env.RENDER_EVIDENCE_SWIFTSHADER_ICD ?? '/usr/lib/chromium/vk_swiftshader_icd.json';
const KIT_LIMIT_BYTES = 60 * 1024 * 1024;

const readJson = async (file: string) => JSON.parse(await readFile(file, 'utf8')) as unknown;

/** A PATH folder holding only TOOLS, each linked to the system's own. */
async function bareToolPath(dir: string): Promise<string> {
  await mkdir(dir);
  for (const tool of TOOLS) {
    const found = execFileSync('/bin/sh', ['-c', `command -v ${tool}`], { env: { PATH: SYSTEM_PATH }, encoding: 'utf8' }).trim();
    await symlink(found, path.join(dir, tool));
  }
  return dir;
}

describe('the hardware-evidence kit, run with nothing but its own files (dawn.node on SwiftShader)', () => {
  let tmp: string;
  let kit: string;
  let bin: string;
  let launcher: SpawnSyncReturns<string>;
  let bundles: string[];

  beforeAll(async () => {
    tmp = await mkdtemp(path.join(os.tmpdir(), 're-gpu-kit-'));
    kit = path.join(tmp, 'kit.tar.xz');
    // Level 0 keeps the test fast; the kit only gets smaller at the script's default level.
    execFileSync('bash', ['scripts/gpu-kit.sh'], {
      env: { ...process.env, GPU_KIT: kit, GPU_KIT_XZ_LEVEL: '0' },
      stdio: ['ignore', 'ignore', 'inherit'],
    });
    bin = await bareToolPath(path.join(tmp, 'bin'));
    const manifest = path.join(tmp, 'aurora-slab.json');
    await writeFile(manifest, JSON.stringify(cheapAuroraJob()));
    const out = path.join(tmp, 'out');
    launcher = spawnSync('/bin/bash', ['scripts/gpu-evidence.sh', manifest], {
      env: { PATH: bin, HOME: tmp, OUT: out, GPU_KIT: kit, VK_ICD_FILENAMES: SWIFTSHADER_ICD },
      encoding: 'utf8',
    });
    const unpacked = path.join(tmp, 'unpacked');
    await mkdir(unpacked);
    const parts = (await readdir(out)).filter((f) => f.startsWith('bundles.tar.xz')).sort();
    const archive = Buffer.concat(await Promise.all(parts.map((p) => readFile(path.join(out, p)))));
    execFileSync('tar', ['-xJ', '-C', unpacked], { input: archive });
    const dir = path.join(unpacked, 'bundles');
    bundles = (await readdir(dir, { withFileTypes: true })).filter((d) => d.isDirectory()).map((d) => path.join(dir, d.name));
  }, 600_000);

  it('is at most 60 MiB, even at the fastest compression', async () => {
    expect((await stat(kit)).size).toBeLessThanOrEqual(KIT_LIMIT_BYTES);
  });

  it('ran where neither node, Chromium nor xz is on the PATH', () => {
    const which = spawnSync('/bin/sh', ['-c', 'command -v node || command -v nodejs || command -v chromium || command -v xz'], {
      env: { PATH: bin },
    });
    expect(which.status).not.toBe(0);
    expect(launcher.stderr).toMatch(/Vulkan driver: as given/);
    // The cheap aurora's step-count gate fails at 8 steps (see cheap-workload.ts): exit 1, measured.
    expect(launcher.stdout + launcher.stderr).not.toMatch(/not measured/);
    expect(launcher.status, launcher.stderr).toBe(1);
  });

  it('writes bundles that validate, verify and name the dawn runtime', async () => {
    expect(bundles).toHaveLength(1);
    for (const b of bundles) {
      expect(await validateWithExportedSchema(await readJson(path.join(b, 'evidence-manifest.json')))).toEqual([]);
      const verify = await runCli(['verify', b]);
      expect(verify.stdout).toContain('verified');
      const info = RendererInfo.parse(await readJson(path.join(b, 'renderer-info.json')));
      expect(info.runtime).toBe('dawn-node');
      expect(info.browser.version).toMatch(/^dawn\.node \(npm webgpu 0\.6\.2\) on Node 20\.20\.2$/);
      expect(CaptureSessionDocument.parse(await readJson(path.join(b, 'capture-session.json'))).runtime).toBe('dawn-node');
      const envelope = (await readJson(path.join(b, 'evidence-manifest.json'))) as { limitations: { id: string; status: string }[] };
      expect(envelope.limitations).toContainEqual(expect.objectContaining({ id: 'dawn-node-runtime', status: 'ACTIVE' }));
    }
  });
});
