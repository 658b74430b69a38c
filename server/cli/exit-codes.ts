/** The exit codes of every subcommand: the one place they are defined (help and README quote this). */
export const EXIT = { ok: 0, failed: 1, notDone: 2, regressed: 3 } as const;
export type ExitCode = (typeof EXIT)[keyof typeof EXIT];

export const EXIT_CODE_MEANINGS: Record<ExitCode, string> = {
  0: 'success: no gate failed (INSUFFICIENT_EVIDENCE is not a failure without --strict); every bundle verified or uploaded',
  1: 'a gate failed (or was INSUFFICIENT_EVIDENCE under --strict); verify or upload: a bundle is corrupt or was refused',
  2: 'the job could not be done: wrong usage, invalid manifest, no browser or WebGPU adapter, device lost, timeout, server unreachable',
  3: 'a gate regressed against its baseline (run --baseline) and none failed',
};

export function exitCodesText(): string {
  return `exit codes:\n${Object.entries(EXIT_CODE_MEANINGS)
    .map(([code, meaning]) => `  ${code}  ${meaning}`)
    .join('\n')}`;
}
