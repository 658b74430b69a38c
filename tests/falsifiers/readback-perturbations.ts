/**
 * Falsifiers that change one real GPU readback of a shipped run: the e2e broken-variants test keeps
 * the measurement of each shipped workload it renders, applies each perturbation here to a copy,
 * recomputes metrics and gates with the real code and asserts the named gates FAIL. Cheaper than a
 * broken graph (no second render) and still the gate's own measured input.
 */
import { type DecodedTarget, decodeTarget } from '../../mechanisms/shared/decoded-target.js';
import { AUDIT_START_OFFSET } from '../../mechanisms/spark-pool/effect-pool.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import type { Measurement } from '../../server/measurement.js';

type Op = (t: DecodedTarget, m: Measurement, primary: string) => Float32Array;

export interface ReadbackPerturbation {
  /** Path under workloads/ without `.json`. */
  workload: string;
  /** Readback `<arm>.<view>`; `@` stands for the workload's primary arm. */
  view: string;
  change: string;
  gates: string[];
  /** The new values of the view, or `swapWith`: exchange it with another readback of the run. */
  op?: Op;
  swapWith?: string;
  /**
   * Or the readbacks kept and one of the seed's numbers in the manifest changed: the graph now
   * differs from the stated seed by exactly that constant, as if the graph had been built wrong.
   */
  seedValue?: { key: string; index: number; value: number };
}

/** The manifest with one `seedValues` entry changed (the perturbation's `seedValue`), or as it was. */
export function perturbSeedValue(manifest: WorkloadManifest, p: ReadbackPerturbation): WorkloadManifest {
  if (!p.seedValue) return manifest;
  const { key, index, value } = p.seedValue;
  const entry = manifest.seedValues?.[key];
  if (!entry || index >= entry.values.length) throw new Error(`no seedValues.${key}[${index}] in ${manifest.id}`);
  const values = entry.values.map((v, i) => (i === index ? value : v));
  return { ...manifest, seedValues: { ...manifest.seedValues, [key]: { ...entry, values } } };
}

const map =
  (f: (v: number, c: number, pixel: number, t: DecodedTarget) => number, channels = [0, 1, 2]): Op =>
  (t) =>
    t.data.map((v, i) => (channels.includes(i % t.channels) ? f(v, i % t.channels, Math.floor(i / t.channels), t) : v));
const scale = (k: number, channels?: number[]) => map((v) => v * k, channels);
const add = (d: number, channels?: number[]) => map((v) => v + d, channels);
const fill = (x: number, channels?: number[]) => map(() => x, channels);
const clampTo = (x: number) => map((v) => Math.min(v, x));
/** +-amplitude in a one-pixel checkerboard: spurious edges and high-frequency variance. */
const checker = (amplitude: number, channels?: number[]) =>
  map((v, _c, p, t) => v + (((p % t.width) + Math.floor(p / t.width)) % 2 ? amplitude : -amplitude), channels);
/** Scale the columns in [from, to) (fractions of the width). */
const columns = (from: number, to: number, k: number): Op =>
  map((v, _c, p, t) => ((p % t.width) / t.width >= from && (p % t.width) / t.width < to ? v * k : v));
/** Move the image by (dx, dy) pixels, zeros shifted in. */
const shift =
  (dx: number, dy: number): Op =>
  (t) => {
    const out = new Float32Array(t.data.length);
    for (let y = 0; y < t.height; y++) {
      for (let x = 0; x < t.width; x++) {
        const sx = x - dx;
        const sy = y - dy;
        if (sx < 0 || sy < 0 || sx >= t.width || sy >= t.height) continue;
        out.set(t.data.subarray((sy * t.width + sx) * t.channels, (sy * t.width + sx + 1) * t.channels), (y * t.width + x) * t.channels);
      }
    }
    return out;
  };
/** Stretch horizontally by k about the centre (nearest sample). */
const stretchX =
  (k: number): Op =>
  (t) => {
    const out = new Float32Array(t.data.length);
    for (let y = 0; y < t.height; y++) {
      for (let x = 0; x < t.width; x++) {
        const sx = Math.round((x - t.width / 2) / k + t.width / 2);
        if (sx >= 0 && sx < t.width)
          out.set(t.data.subarray((y * t.width + sx) * t.channels, (y * t.width + sx + 1) * t.channels), (y * t.width + x) * t.channels);
      }
    }
    return out;
  };
/** Every pixel's RGB scaled to unit length (zero vectors kept). */
const normalizeRgb: Op = (t) =>
  t.data.map((v, i) => {
    const o = i - (i % t.channels);
    const len = Math.hypot(t.data[o]!, t.data[o + 1]!, t.data[o + 2]!);
    return i % t.channels < 3 && len > 0 ? v / len : v;
  });
/** The RGB of another readback of the same run (same size), alpha kept. */
const copyFrom =
  (view: string, channels = [0, 1, 2]): Op =>
  (t, m, primary) => {
    const other = decodeTarget(m.readbacks.find((r) => r.name === resolveView(view, primary))!);
    return t.data.map((v, i) => (channels.includes(i % t.channels) ? other.data[i]! : v));
  };

/** The image plus a copy of it moved from its brightest pixel (a source) to ghostCentre(t) = mix(source, centre, t). */
const copiedToGhostCentre =
  (t: number): Op =>
  (img, m, primary) => {
    let peak = 0;
    for (let i = 1; i < img.width * img.height; i++) if (img.data[i * img.channels]! > img.data[peak * img.channels]!) peak = i;
    const [px, py] = [(peak % img.width) + 0.5, Math.floor(peak / img.width) + 0.5];
    const moved = shift(Math.round(t * (img.width / 2 - px)), Math.round(t * (img.height / 2 - py)))(img, m, primary);
    return img.data.map((v, i) => (i % img.channels < 3 ? v + moved[i]! : v));
  };

/** Each pixel scaled by f of the same pixel of another readback of the run (its RGBA). */
const scaledBy =
  (view: string, f: (other: number[]) => number): Op =>
  (t, m, primary) => {
    const other = decodeTarget(m.readbacks.find((r) => r.name === resolveView(view, primary))!);
    const at = (p: number) => Array.from(other.data.subarray(p * other.channels, (p + 1) * other.channels));
    return t.data.map((v, i) => (i % t.channels < 3 ? v * f(at(Math.floor(i / t.channels))) : v));
  };

/**
 * Each covered pixel (alpha > 0.5) i of a wake diagnostic view, whose channel 0 is the wake's t,
 * takes channels 1 and 2 from `value(k, i, read)`, k the covered pixel of `from` whose t is
 * nearest and `read` any readback of the run: the layer drawn with another layer's field along t.
 */
const alongNearestT =
  (from: string, value: (k: number, i: number, read: (view: string) => Float32Array) => number[]): Op =>
  (t, m, primary) => {
    const cache = new Map<string, Float32Array>();
    const read = (v: string) => {
      if (!cache.has(v)) cache.set(v, decodeTarget(m.readbacks.find((r) => r.name === resolveView(v, primary))!).data);
      return cache.get(v)!;
    };
    const src = read(from);
    const n = t.width * t.height;
    const keys = Array.from({ length: n }, (_, k) => k)
      .filter((k) => src[k * 4 + 3]! > 0.5)
      .sort((x, y) => src[x * 4]! - src[y * 4]!);
    const out = t.data.slice();
    for (let i = 0; i < n; i++) {
      if (t.data[i * 4 + 3]! <= 0.5 || !keys.length) continue;
      let lo = 0;
      let hi = keys.length - 1;
      while (lo < hi) {
        const mid = (lo + hi) >> 1;
        if (src[keys[mid]! * 4]! < t.data[i * 4]!) lo = mid + 1;
        else hi = mid;
      }
      value(keys[lo]!, i, read).forEach((v, c) => (out[i * 4 + 1 + c] = v));
    }
    return out;
  };

/** `@.<view>` names a view of the primary arm (the comparison's candidate, else `main`). */
export const resolveView = (view: string, primary: string): string => (view.startsWith('@.') ? `${primary}.${view.slice(2)}` : view);

/** A copy of the measurement whose readback `view` holds `op`'s values (stored as float32). */
export function perturbReadback(m: Measurement, p: ReadbackPerturbation, primary: string): Measurement {
  const index = (view: string) => {
    const name = resolveView(view, primary);
    const i = m.readbacks.findIndex((r) => r.name === name);
    if (i < 0) throw new Error(`no readback ${name} in this run (${m.readbacks.map((r) => r.name).join(', ')})`);
    return i;
  };
  const i = index(p.view);
  if (p.swapWith) {
    const j = index(p.swapWith);
    const readbacks = [...m.readbacks];
    readbacks[i] = { ...m.readbacks[j]!, name: m.readbacks[i]!.name, slot: m.readbacks[i]!.slot, role: m.readbacks[i]!.role };
    readbacks[j] = { ...m.readbacks[i]!, name: m.readbacks[j]!.name, slot: m.readbacks[j]!.slot, role: m.readbacks[j]!.role };
    return { ...m, readbacks };
  }
  if (!p.op) {
    if (p.seedValue) return m;
    throw new Error(`perturbation of ${p.view} names neither an op, a view to swap with nor a seed value`);
  }
  const t = decodeTarget(m.readbacks[i]!);
  const data = p.op(t, m, primary);
  const bytes = new Uint8Array(data.buffer.slice(0));
  const readbacks = [...m.readbacks];
  // What the page encoded for storage was the unperturbed readback: the perturbed one has none.
  const { stored: _stored, ...read } = m.readbacks[i]!;
  readbacks[i] = { ...read, texelType: 'float32', bytesPerRow: t.width * t.channels * 4, byteLength: bytes.byteLength, bytes };
  return { ...m, readbacks };
}

const SLOTS_METALNESS = [0];
const SLOTS_ROUGHNESS_AFTER = [2];

export const READBACK_PERTURBATIONS: ReadbackPerturbation[] = [
  // AO
  { workload: 'ao/gtao-wall-receiver', view: '@.visibility', change: 'visibility halved', gates: ['sky-visibility'], op: scale(0.5, [0]) },
  {
    workload: 'ao/gtao-wall-receiver',
    view: '@.visibility',
    change: 'visibility 1 everywhere (no contact shadow)',
    gates: ['contact-darkens', 'ground-truth-visibility'],
    op: fill(1, [0]),
  },
  {
    workload: 'ao/gtao-bilateral-formula',
    view: '@.visibility',
    change: "visibility replaced by the half-scale target's ordinary texture filtering (no depth weight)",
    gates: ['bilateral-weight-formula'],
    op: copyFrom('@.raw-visibility', [0]),
  },
  {
    workload: 'ao/gtao-wall-receiver',
    view: 'x-portrait.visibility',
    change: "the portrait extreme's visibility 0 everywhere (occlusion far from every occluder)",
    gates: ['aspect-footprint'],
    op: fill(0, [0]),
  },
  {
    workload: 'ao/gtao-open-plane',
    view: '@.visibility',
    change: 'visibility halved',
    gates: ['open-plane-visibility', 'sky-visibility'],
    op: scale(0.5, [0]),
  },
  {
    workload: 'ao/gtao-emissive-only',
    view: '@.hdr',
    change: 'the AO arm image halved',
    gates: ['ao-leaves-emissive-light'],
    op: scale(0.5),
  },
  {
    workload: 'ao/gtao-transparent',
    view: '@.hdr',
    change: 'the AO arm image halved',
    gates: ['transparent-unchanged-by-ao'],
    op: scale(0.5),
  },
  {
    workload: 'ao/gtao-transparent',
    view: '@.hdr',
    change: "the AO arm image replaced by the no-AO arm's",
    gates: ['opaque-occluded-darkened'],
    op: copyFrom('no-ao.hdr'),
  },
  {
    workload: 'ao/gtao-transparent-policy',
    view: '@.hdr',
    change: "the AO arm image replaced by the no-AO arm's",
    gates: ['authored-policy-darkens-transparent'],
    op: copyFrom('no-ao.hdr'),
  },
  {
    workload: 'ao/gtao-screen-edge',
    view: '@.visibility-edge',
    change: 'the visibility with the box out of view scaled by 0.6 (contact kept at the edge)',
    gates: ['edge-contact-lost'],
    op: scale(0.6, [0]),
  },
  {
    workload: 'ao/gtao-authored-screen-edge',
    view: '@.visibility-edge',
    change: 'the authored visibility with the box out of view raised by 0.1 (contact lost at the edge)',
    gates: ['authored-contact-kept-at-edge'],
    op: add(0.1, [0]),
  },
  {
    workload: 'ao/gtao-screen-edge',
    view: '@.visibility-occluder-lifted',
    change: 'the lifted-box visibility replaced by the in-contact one (no dynamic contact)',
    gates: ['screen-contact-follows-occluder'],
    op: copyFrom('@.visibility'),
  },
  {
    workload: 'ao/gtao-authored-aomap',
    view: '@.visibility-occluder-lifted',
    change: 'the authored visibility with the box lifted raised by 0.1 (the map followed the box)',
    gates: ['authored-contact-static'],
    op: add(0.1, [0]),
  },
  {
    workload: 'ao/gtao-deferred-indirect',
    view: '@.hdr',
    change: "the AO arm image replaced by the no-AO arm's",
    gates: ['contact-darkens-indirect'],
    op: copyFrom('no-ao.hdr'),
  },
  {
    workload: 'ao/gtao-deferred-direct-only',
    view: '@.hdr',
    change: 'the AO arm image halved',
    gates: ['ao-leaves-direct-light'],
    op: scale(0.5),
  },
  {
    workload: 'ao/gtao-tier-full',
    view: '@.visibility',
    change: 'a one-pixel checkerboard of +-0.2 on the reconstructed visibility',
    gates: ['denoised-variance-below-raw'],
    op: checker(0.2, [0]),
  },
  {
    workload: 'ao/gtao-tier-full',
    view: '@.visibility-no-foreground',
    change: 'the no-foreground reference visibility raised by 0.5',
    gates: ['thin-silhouette-no-halo'],
    op: add(0.5, [0]),
  },
  {
    workload: 'ao/gtao-tier-balanced',
    view: '@.visibility',
    change: 'a one-pixel checkerboard of +-0.2 on the reconstructed visibility',
    gates: ['denoised-variance-below-raw'],
    op: checker(0.2, [0]),
  },
  {
    workload: 'ao/gtao-tier-balanced',
    view: '@.visibility-no-foreground',
    change: 'the no-foreground reference visibility raised by 0.5',
    gates: ['no-cross-edge-halo'],
    op: add(0.5, [0]),
  },
  {
    workload: 'ao/gtao-smooth-normals',
    view: '@.visibility',
    change: 'the MRT-normal visibility replaced by the depth-reconstructed-normal one',
    gates: ['smooth-surface-not-faceted'],
    op: copyFrom('depth-normal.visibility', [0]),
  },
  {
    workload: 'ao/gtao-tier-constrained',
    view: '@.visibility',
    change: 'visibility 1 everywhere (no contact shadow)',
    gates: ['contact-still-darkens'],
    op: fill(1, [0]),
  },
  {
    workload: 'ao/gtao-physics-scale',
    view: '@.visibility',
    change: "the centimetre world's visibility halved",
    gates: ['same-ao-at-two-scales'],
    op: scale(0.5, [0]),
  },
  {
    workload: 'ao/gtao-physics-scale',
    view: '@.geometry',
    change: "the centimetre world's world positions 1% larger (an sRender off by 1%)",
    gates: ['s-render-from-meters-per-unit'],
    op: scale(1.01, [2]),
  },
  {
    workload: 'ao/gtao-physics-scale',
    view: 'x-rebased.visibility',
    change: "the rebased extreme's visibility halved",
    gates: ['same-ao-after-origin-rebase'],
    op: scale(0.5, [0]),
  },
  {
    workload: 'ao/gtao-authored-direct-only',
    view: '@.hdr',
    change: 'the authored-AO arm image halved',
    gates: ['authored-ao-leaves-direct-light'],
    op: scale(0.5),
  },
  {
    workload: 'ao/gtao-authored-aomap',
    view: '@.hdr',
    change: "the authored-AO arm image replaced by the no-AO arm's",
    gates: ['authored-occlusion-darkens-indirect'],
    op: copyFrom('no-ao.hdr'),
  },
  {
    workload: 'ao/gtao-ui-overlay',
    view: '@.hdr',
    change: 'the displayed frame halved, UI included',
    gates: ['ui-unchanged-by-ao'],
    op: scale(0.5),
  },
  {
    workload: 'ao/gtao-ui-overlay',
    view: '@.lit-hdr',
    change: 'the lit HDR frame before display doubled',
    gates: ['ao-before-tone-mapping'],
    op: scale(2),
  },
  {
    workload: 'ao/gtao-history',
    view: '@.visibility-after-direct-light',
    change: 'the visibility after the sun dimmed lowered by 0.1',
    gates: ['direct-light-leaves-visibility'],
    op: add(-0.1, [0]),
  },
  {
    workload: 'ao/gtao-history',
    view: '@.visibility-after-emissive',
    change: 'the visibility after the box starts to glow lowered by 0.1',
    gates: ['emissive-leaves-visibility'],
    op: add(-0.1, [0]),
  },
  {
    workload: 'ao/gtao-temporal',
    view: '@.hdr-after-cut',
    change: 'the first frame after the cut doubled (a trail of history)',
    gates: ['camera-cut-no-trail'],
    op: scale(2),
  },
  // Materials
  {
    workload: 'materials/gold-walnut-plate',
    view: '@.f0-dielectric',
    change: 'the dielectric probe doubled',
    gates: ['dielectric-f0-measured'],
    op: scale(2),
  },
  {
    workload: 'materials/gold-walnut-plate',
    view: '@.slots',
    change: 'roughness after AA lowered by 0.5',
    gates: ['aa-never-lowers-roughness'],
    op: add(-0.5, SLOTS_ROUGHNESS_AFTER),
  },
  {
    workload: 'materials/gold-walnut-plate',
    view: '@.slots',
    change: 'roughness after AA raised by 2',
    gates: ['aa-roughness-at-most-one'],
    op: add(2, SLOTS_ROUGHNESS_AFTER),
  },
  {
    workload: 'materials/gold-walnut-plate',
    view: '@.normal',
    change: 'normals scaled by 1.5',
    gates: ['normals-unit-mean', 'normals-unit-max'],
    op: scale(1.5),
  },
  {
    workload: 'materials/gold-walnut-plate',
    view: '@.height',
    change: 'the height doubled (a normal from half the height it read, or a bump strength of its own)',
    gates: ['derivative-normal-is-seed-formula'],
    op: scale(2, [0]),
  },
  {
    workload: 'materials/gold-walnut-plate',
    view: '@.footprint',
    change: 'the box statistic doubled (a uniform over the pixel taken with 1/6 for 1/12)',
    gates: ['box-variance-is-seed-formula'],
    op: scale(2, [2]),
  },
  {
    workload: 'materials/footprint-aa-plate',
    view: '@.normal-mip-2',
    change: 'every level-2 texel of the normal-mean texture renormalized (the mip stores a unit normal, its length lost)',
    gates: ['mip-stores-normal-mean', 'mip-variance-is-seed-formula'],
    op: normalizeRgb,
  },
  {
    workload: 'materials/footprint-aa-plate',
    view: '@.detail-normal',
    change: 'a one-pixel checkerboard of +-0.01 on the full-detail normal (differences the statistic did not see)',
    gates: ['box-variance-is-seed-formula'],
    op: checker(0.01),
  },
  {
    workload: 'materials/fresnel-furnace-probes',
    view: '@.f0-dielectric',
    change: 'the dielectric probe doubled',
    gates: ['dielectric-f0-measured'],
    op: scale(2),
  },
  {
    workload: 'materials/fresnel-furnace-probes',
    view: '@.f0-water',
    change: 'the water probe doubled',
    gates: ['water-f0-measured'],
    op: scale(2),
  },
  {
    workload: 'materials/fresnel-furnace-probes',
    view: '@.f0-clearcoat',
    change: 'the clearcoat probe doubled',
    gates: ['clearcoat-f0'],
    op: scale(2),
  },
  {
    workload: 'materials/fresnel-furnace-probes',
    view: '@.f0-clearcoat',
    change: "the clearcoat probe replaced by the water probe's",
    gates: ['clearcoat-is-not-water'],
    op: copyFrom('@.f0-water'),
  },
  {
    workload: 'materials/fresnel-furnace-probes',
    view: '@.grazing-clearcoat',
    change: "the grazing clearcoat probe replaced by the grazing water probe's",
    gates: ['clearcoat-mismatch-at-grazing'],
    op: copyFrom('@.grazing-water'),
  },
  {
    workload: 'materials/fresnel-furnace-probes',
    view: '@.conductor-gold',
    change: 'the gold conductor probe halved',
    gates: ['conductor-returns-base-colour'],
    op: scale(0.5),
  },
  {
    workload: 'materials/fresnel-furnace-probes',
    view: '@.furnace',
    change: 'the furnace doubled',
    gates: ['furnace-max-radiance'],
    op: scale(2),
  },
  {
    workload: 'materials/triplanar-ledger',
    view: '@.triplanar-weights',
    change: 'the blend weights raised by 0.01',
    gates: ['triplanar-weights-sharpened'],
    op: add(0.01),
  },
  {
    workload: 'materials/triplanar-ledger',
    view: '@.own-triplanar-k1',
    change: "the k = 1 projection replaced by the sharpened weights' readback",
    gates: ['triplanar-matches-r185-at-k1'],
    op: copyFrom('@.triplanar-weights'),
  },
  {
    workload: 'materials/leased-cause-map',
    view: '@.hdr',
    change: 'the leased map 0.01 above generation 0 (the producer wrote something else)',
    gates: ['leased-map-is-generation-0', 'leased-map-unchanged'],
    op: add(0.01),
  },
  {
    workload: 'materials/leased-cause-map',
    view: '@.next',
    change: "the next generation's map 0.01 above generation 1",
    gates: ['next-map-is-generation-1'],
    op: add(0.01),
  },
  {
    workload: 'materials/oxide-dirt-layers',
    view: '@.base-colour',
    change: 'the base colour the slots used raised by 0.01',
    gates: ['substrate-owns-its-bundle', 'oxide-owns-its-bundle', 'dirt-owns-its-bundle'],
    op: add(0.01),
  },
  {
    workload: 'materials/oxide-dirt-layers',
    view: '@.response',
    change: 'the clearcoat raised by 0.01 (a coating outside its mask)',
    gates: ['coating-own-mask'],
    op: add(0.01, [2]),
  },
  {
    workload: 'materials/node-slots-lighting',
    view: '@.hdr',
    change: 'the node-slot render 1% brighter than the stock one',
    gates: ['slots-keep-lighting', 'slots-keep-shadow', 'slots-keep-physical-lobes'],
    op: scale(1.01),
  },
  {
    workload: 'materials/node-slots-lighting',
    view: '@.hdr',
    change: 'the node-slot render with the shadow lost (the stock render without it)',
    gates: ['slots-keep-shadow'],
    op: copyFrom('@.stock-unshadowed'),
  },
  {
    workload: 'materials/node-slots-lighting',
    view: '@.hdr',
    change: 'the node-slot render with the physical lobes lost (the stock render without them)',
    gates: ['slots-keep-physical-lobes'],
    op: copyFrom('@.stock-no-lobes'),
  },
  {
    workload: 'materials/tiling-taps-ledger',
    view: 'x-aniso.hdr',
    change: "the manual anisotropic taps' image replaced by the hardware trilinear one (taps that show nothing)",
    gates: ['aniso-taps-show-close-inspection-value'],
    op: copyFrom('@.hdr'),
  },
  {
    workload: 'materials/tiling-taps-ledger',
    view: '@.hdr',
    change: 'the left quarter of the body uncovered (alpha 0)',
    gates: ['covered-fragments-match-body'],
    op: map((v, _c, p, t) => ((p % t.width) / t.width < 0.25 ? 0 : v), [3]),
  },
  {
    workload: 'materials/tiling-taps-ledger',
    view: '@.fragment-count',
    change: 'every covered pixel rasterized twice (back faces drawn too)',
    gates: ['overdraw-one-fragment-per-pixel', 'no-pixel-shaded-twice'],
    op: scale(2, [0]),
  },
  {
    workload: 'materials/lava-ebony-emission',
    view: '@.emission',
    change: 'emission clipped at 1',
    gates: ['emission-is-hdr'],
    op: clampTo(1),
  },
  {
    workload: 'materials/lava-ebony-emission',
    view: '@.hdr',
    change: 'the HDR frame clipped at 1',
    gates: ['hdr-not-clipped'],
    op: clampTo(1),
  },
  {
    workload: 'materials/lava-ebony-emission',
    view: '@.molten-mask',
    change: 'the molten mask 0 everywhere',
    gates: ['emission-only-where-molten'],
    op: fill(0),
  },
  {
    workload: 'materials/lava-ebony-emission',
    view: '@.slots',
    change: 'metalness 0.5 everywhere',
    gates: ['metalness-endpoints'],
    op: fill(0.5, SLOTS_METALNESS),
  },
  {
    workload: 'materials/stylized-palette-plate',
    view: '@.colour',
    change: 'base colour raised by 0.01, off the palette levels',
    gates: ['colours-on-palette'],
    op: add(0.01),
  },
  {
    workload: 'materials/stylized-palette-plate',
    view: '@.slots',
    change: 'metalness 0.5 everywhere',
    gates: ['metalness-endpoints', 'identity-slots-untouched'],
    op: fill(0.5, SLOTS_METALNESS),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.colour',
    change: 'a one-pixel checkerboard of +-0.3 on the colour channel',
    gates: ['colour-boundaries-agree'],
    op: checker(0.3),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.roughness',
    change: 'a one-pixel checkerboard of +-0.3 on the roughness channel',
    gates: ['roughness-boundaries-agree'],
    op: checker(0.3),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.colour',
    change: 'colour scaled by 1.2 (weights summing to 1.2)',
    gates: ['transition-weights-normalized'],
    op: scale(1.2),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.semantic-id',
    change: 'every semantic id 0',
    gates: ['identities-present'],
    op: fill(0, [0]),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.normal',
    change: 'a one-pixel checkerboard of +-0.3 on the normal channel',
    gates: ['normal-boundaries-agree'],
    op: checker(0.3),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.weight-probe',
    change: 'metalness 0.5 everywhere (a fractional endpoint)',
    gates: ['metalness-matches-identity-bundle'],
    op: fill(0.5, [2]),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.weight-probe',
    change: 'every pixel inside a transition (min(w, 1 - w) = 0.3 everywhere)',
    gates: ['transitions-within-footprint'],
    op: fill(0.3, [0]),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.weight-probe',
    change: 'reef weight 0.5 everywhere, the exclusion included',
    gates: ['reef-exclusion-hard'],
    op: fill(0.5, [1]),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.elevation',
    change: 'the displaced surface height doubled (metres taken as world units at metersPerWorldUnit 2)',
    gates: ['displacement-in-meters'],
    op: scale(2, [1]),
  },
  {
    workload: 'materials/coast-terrain',
    view: '@.normal',
    change: 'the normal x component raised by 0.03 (a gradient not of the elevation)',
    gates: ['normal-from-same-height'],
    op: add(0.03, [0]),
  },
  {
    workload: 'materials/physics-boundary',
    view: '@.wet',
    change: 'the wet-state render replaced by the full-state render',
    gates: ['wet-state-changes-render'],
    op: copyFrom('@.full'),
  },
  // VFX
  {
    workload: 'vfx/aurora-slab',
    view: '@.hdr',
    change: 'the screen-step image scaled by 1.5',
    gates: ['p95-radiance-step-independent'],
    op: scale(1.5),
  },
  {
    workload: 'vfx/aurora-probe',
    view: '@.probe',
    change: 'column 0 of the probe x10 (a seam at the azimuth wrap)',
    gates: ['probe-wraps-without-seam'],
    op: columns(0, 1 / 32, 10),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.ray-interval',
    change: 'every exit one unit later',
    gates: ['ray-interval-matches-slab'],
    op: add(1, [1]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.ray-interval',
    change: 'the step length x1.01',
    gates: ['uniform-step-length'],
    op: scale(1.01, [2]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.ray-samples',
    change: 'one sample more per ray',
    gates: ['seed-screen-step-count'],
    op: add(1, [3]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.ray-samples',
    change: 'the last sample x1.05 (a growing step schedule)',
    gates: ['uniform-sample-spacing'],
    op: scale(1.05, [1]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.ray-samples',
    change: 'the jitter read back doubled (the first sample advanced an eighth of a step per unit jitter)',
    gates: ['start-jitter-quarter-step'],
    op: scale(2, [2]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.ray-samples-next-frame',
    change: "the next frame's jitter equal to this frame's",
    gates: ['start-jitter-per-frame'],
    op: copyFrom('@.ray-samples', [2]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.radiance-raw',
    change: 'the radiance before the multiplier x1.05',
    gates: ['radiance-multiplier-0-05'],
    op: scale(1.05),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.radiance-raw',
    change: 'the red radiance x1.2',
    gates: ['colour-ramp-seed-colours'],
    op: scale(1.2, [0]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.density-q',
    change: 'q.y + 0.01 (a faster time flow)',
    gates: ['curtain-warp-seed'],
    op: add(0.01, [1]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.density-octaves',
    change: 'the first octave + 0.01',
    gates: ['curtain-octaves-seed'],
    op: add(0.01, [0]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.density-raw',
    change: 'the raw density x1.01',
    gates: ['curtain-density-seed'],
    op: scale(1.01, [1]),
  },
  {
    workload: 'vfx/aurora-probe',
    view: '@.sample-0-geometry',
    change: "the first sample's direction y + 0.01",
    gates: ['probe-directions-seed'],
    op: add(0.01, [1]),
  },
  {
    workload: 'vfx/aurora-probe',
    view: '@.sample-1-radiance',
    change: "the second sample's radiance x1.5",
    gates: ['probe-averages-four-samples'],
    op: scale(1.5),
  },
  {
    workload: 'vfx/aurora-probe',
    view: '@.sample-2-radiance',
    change: 'one ray sample more',
    gates: ['probe-40-steps'],
    op: add(1, [3]),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.composite',
    change: 'the scene behind the aurora attenuated by 3%',
    gates: ['emission-separable-from-scene'],
    op: scale(0.97),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.unit-density-radiance',
    change: 'a distance extinction exp(-entry / 2000) on each ray',
    gates: ['no-extinction-no-elevation-gate'],
    op: scaledBy('@.ray-interval', ([entry]) => Math.exp(-entry! / 2000)),
  },
  {
    workload: 'vfx/aurora-slab',
    view: '@.unit-density-radiance',
    change: 'an elevation gate smoothstep(0, 0.3, ray y)',
    gates: ['no-extinction-no-elevation-gate'],
    op: scaledBy('@.ray-direction', ([, y]) => {
      const k = Math.min(1, Math.max(0, y! / 0.3));
      return k * k * (3 - 2 * k);
    }),
  },
  { workload: 'vfx/aurora-probe', view: '@.probe', change: 'the probe x1.2', gates: ['probe-steps-near-reference'], op: scale(1.2) },
  {
    workload: 'vfx/aurora-probe',
    view: '@.screen-match',
    change: "the screen material's radiance x1.02 (a multiplier of 0.051 in one material)",
    gates: ['screen-and-probe-same-radiance'],
    op: scale(1.02),
  },
  { workload: 'vfx/lens-flare', view: '@.plate', change: 'the HDR plate x0.1', gates: ['emitter-is-hdr'], op: scale(0.1) },
  {
    workload: 'vfx/lens-flare',
    view: '@.hot-mask',
    change: 'the extraction mask 1 everywhere',
    gates: ['extraction-rejects-below-4'],
    op: fill(1),
  },
  { workload: 'vfx/lens-flare', view: '@.hot-mask', change: 'the extraction mask x1.1', gates: ['hot-response-curve'], op: scale(1.1) },
  {
    workload: 'vfx/lens-flare',
    view: '@.graded-plate',
    change: 'the graded plate x1.05 (a gain of 0.83 instead of 0.79)',
    gates: ['plate-grading'],
    op: scale(1.05),
  },
  {
    workload: 'vfx/lens-flare',
    view: '@.ghost-03',
    change: 'one isolated ghost moved 4 px down',
    gates: ['ghosts-on-optical-axis', 'ghost-centres-at-derived-positions'],
    op: shift(0, 4),
  },
  {
    workload: 'vfx/lens-flare',
    view: '@.shape-fov-b',
    change: 'the pupil at the second FOV stretched x2 horizontally',
    gates: ['pupil-shape-fov-invariant', 'pupil-size-fov-invariant'],
    op: stretchX(2),
  },
  {
    workload: 'vfx/lens-flare',
    view: '@.shape-fov-a',
    change: 'the pupil stretched x4/3 horizontally (distances in UV, not aspect-correct sensor units)',
    gates: ['pupil-deformed-by-field-angle'],
    op: stretchX(4 / 3),
  },
  {
    workload: 'vfx/lens-flare',
    view: '@.ghost-12',
    change: "the first image ghost's red x1.1",
    gates: ['image-ghosts-seed'],
    op: scale(1.1, [0]),
  },
  { workload: 'vfx/lens-flare', view: '@.ghost-16', change: 'the spectral ring moved 1 px right', gates: ['ring-seed'], op: shift(1, 0) },
  { workload: 'vfx/lens-flare', view: '@.ghost-17', change: 'the star moved 1 px right', gates: ['star-seed'], op: shift(1, 0) },
  {
    workload: 'vfx/lens-flare',
    view: '@.ghost-17',
    change: 'a second star at the centre of the warm pupil (t = 1.62)',
    gates: ['star-seed'],
    op: copiedToGhostCentre(1.62),
  },
  {
    workload: 'vfx/lens-flare',
    view: '@.source-off-frame',
    change: 'the off-frame visibility x0.9',
    gates: ['visibility-seed'],
    op: scale(0.9, [3]),
  },
  { workload: 'vfx/lens-flare', view: '@.source-far', change: 'the far source u + 0.5', gates: ['source-bound-seed'], op: add(0.5, [0]) },
  {
    workload: 'vfx/lens-flare',
    view: '@.field-basis',
    change: 'the field cosine - 0.01',
    gates: ['field-basis-seed'],
    op: add(-0.01, [2]),
  },
  { workload: 'vfx/lens-flare', view: '@.mix-zero', change: 'the film output x1.01', gates: ['film-stage-seed'], op: scale(1.01) },
  {
    workload: 'vfx/lens-flare',
    view: '@.flare-only',
    change: 'the flare on black plus a copy of ghost 3 moved 6 px (an unlisted centre)',
    gates: ['finite-ghost-family'],
    op: (t, m, primary) => {
      const ghost = decodeTarget(m.readbacks.find((r) => r.name === resolveView('@.ghost-03', primary))!);
      const moved = shift(6, 0)(ghost, m, primary);
      return t.data.map((v, i) => (i % t.channels < 3 ? v + moved[i]! : v));
    },
  },
  { workload: 'vfx/lens-flare', view: '@.plate', change: 'the plate moved 2 px right', gates: ['detected-sun-at-source'], op: shift(2, 0) },
  {
    workload: 'vfx/lens-flare-bloom',
    view: '@.bloom-seed-halo',
    change: "the halo seed's green x1.1 (a tint of 0.33 instead of 0.30)",
    gates: ['bloom-seeds-seed'],
    op: scale(1.1, [1]),
  },
  {
    workload: 'vfx/lens-flare',
    view: '@.ring-off-frame',
    change: 'the ring kept, the seed fade starting at 0.05 UV instead of 0.02 (no fade 0.030 UV beyond the frame)',
    gates: ['ring-off-frame-fade-seed'],
    seedValue: { key: 'spectral-ring', index: 6, value: 0.05 },
  },
  {
    workload: 'vfx/lens-flare',
    view: '@.display',
    change: 'the display output kept, the seed exposure 1 instead of 0.92',
    gates: ['aces-output-exposure-0-92'],
    seedValue: { key: 'output-transform', index: 0, value: 1 },
  },
  {
    workload: 'vfx/lens-flare-initial',
    view: '@.plate',
    change: 'the plate kept, the seed initial source u 0.795 instead of 0.785 (1.3 px)',
    gates: ['initial-source-uv'],
    seedValue: { key: 'initial-source-uv', index: 0, value: 0.795 },
  },
  {
    workload: 'vfx/lens-flare-bloom',
    view: '@.no-bloom',
    change: 'the no-bloom baseline without the flare (the flare only appears with bloom)',
    gates: ['bloom-not-only-shape', 'no-bloom-baseline-legible'],
    op: copyFrom('@.mix-zero'),
  },
  {
    workload: 'vfx/lens-flare-bloom',
    view: '@.hdr',
    change: "the final image replaced by the no-bloom baseline's",
    gates: ['bloom-responds-to-hdr'],
    op: copyFrom('@.no-bloom'),
  },
  {
    workload: 'vfx/hologram',
    view: '@.near-density',
    change: 'near scanline density halved',
    gates: ['near-scanlines-band-mean'],
    op: scale(0.5, [0]),
  },
  { workload: 'vfx/hologram', view: '@.hdr', change: 'the mid-handover frame tripled', gates: ['complementary-discards'], op: scale(3) },
  {
    workload: 'vfx/hologram',
    view: '@.height-current',
    change: "the current shape's surviving heights raised by 0.3 (a line ahead of the seed's timing)",
    gates: ['sweep-at-seed-progress'],
    op: add(0.3, [0]),
  },
  { workload: 'vfx/hologram', view: '@.rim-terms', change: 'the squashed rim alpha halved', gates: ['alpha-formula'], op: scale(0.5, [3]) },
  {
    workload: 'vfx/hologram',
    view: '@.near-terms',
    change: 'the near shell alpha halved (the rim gain term halved in dark bands)',
    gates: ['alpha-formula', 'rim-survives-dark-bands'],
    op: scale(0.5, [3]),
  },
  {
    workload: 'vfx/hologram',
    view: '@.spin-phase',
    change: 'the world height of the spinning shape read 1 cm higher (a band phase off the world height by 0.2 periods)',
    gates: ['scanline-phase-world-height'],
    op: add(0.01, [0]),
  },
  {
    workload: 'vfx/hologram',
    view: '@.order-b',
    change: 'the reversed-order composite halved (the second shell lost, as a depth-writing pass would)',
    gates: ['additive-order-independent'],
    op: scale(0.5),
  },
  {
    workload: 'vfx/hologram',
    view: '@.glitch-audit',
    change: 'every vertex gate raised by 0.01 (no vertex held at exactly zero)',
    gates: ['glitch-gate-formula', 'glitch-mostly-zero'],
    op: add(0.01, [1]),
  },
  {
    workload: 'vfx/hologram',
    view: '@.glitch-audit',
    change: 'every vertex gate 0 (the glitch disabled)',
    gates: ['glitch-band-displaces'],
    op: fill(0, [1]),
  },
  {
    workload: 'vfx/hologram',
    view: '@.glitch-audit',
    change: 'the X offset moved by 0.5 (X and Z no longer offset alike, beyond the gate)',
    gates: ['glitch-offset-xz-within-gate'],
    op: add(0.5, [2]),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.hierarchy',
    change: 'the spark column x0.001',
    gates: ['spark-above-projectile'],
    op: columns(0, 0.25, 0.001),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.hierarchy',
    change: 'the projectile column x0.001',
    gates: ['projectile-above-laser'],
    op: columns(0.25, 0.5, 0.001),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.hierarchy',
    change: 'the laser column x0.001',
    gates: ['laser-above-surface'],
    op: columns(0.5, 0.75, 0.001),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.audit-state',
    change: 'every spark 1 cm higher than the seed trajectory puts it',
    gates: ['trajectory-seed-formula'],
    op: add(0.01, [1]),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.audit-scale',
    change: 'every spark scale x0.9',
    gates: ['scale-seed-formula'],
    op: scale(0.9, [0]),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.audit-scale',
    change: 'every spark age read 0.01 s late',
    gates: ['age-from-spawn-time'],
    op: add(0.01, [1]),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.audit-material',
    change: 'the spark colour x1.05',
    gates: ['hdr-colour-seed-ramp'],
    op: scale(1.05),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.audit-velocity',
    change: 'X/Z start velocities x1.2 (a spawn range of [-2.4, 2.4])',
    gates: ['spawn-velocity-within-2'],
    op: map((v) => (v - AUDIT_START_OFFSET) * 1.2 + AUDIT_START_OFFSET, [0, 2]),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.audit-velocity',
    change: 'X/Z start velocities x0.8 (a spawn range of [-1.6, 1.6])',
    gates: ['spawn-velocity-spans-2'],
    op: map((v) => (v - AUDIT_START_OFFSET) * 0.8 + AUDIT_START_OFFSET, [0, 2]),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.sprite-footprint',
    change: 'the whole sprite quad covered (a square sprite, no circular mask)',
    gates: ['sprite-radius-0-4'],
    op: fill(1, [3]),
  },
  {
    workload: 'vfx/spark-pool',
    view: '@.hierarchy',
    change: 'the spark column x1.01 (a multiplier of 80.8)',
    gates: ['hdr-multipliers-80-30-10'],
    op: columns(0, 0.25, 1.01),
  },
  {
    workload: 'vfx/spark-pool-overflow',
    view: '@.audit',
    change: 'every audited entity id off by one',
    gates: ['dense-swap-invariant'],
    op: add(1, [0]),
  },
  {
    workload: 'vfx/spark-pool-overflow',
    view: '@.audit-velocity',
    change: 'X/Z start velocities x0.8 (a spawn range of [-1.6, 1.6])',
    gates: ['spawn-velocity-spans-2'],
    op: map((v) => (v - AUDIT_START_OFFSET) * 0.8 + AUDIT_START_OFFSET, [0, 2]),
  },
  {
    workload: 'vfx/spark-pool-overflow',
    view: '@.hdr-rerun',
    change: 'the same-seed rerun brightened by 0.01',
    gates: ['seeded-rerun-identical'],
    op: add(0.01),
  },
  {
    workload: 'vfx/debris-pool',
    view: '@.audit',
    change: 'every audited entity id off by one',
    gates: ['dense-swap-invariant'],
    op: add(1, [0]),
  },
  {
    workload: 'vfx/debris-pool',
    view: '@.audit-material',
    change: 'isOrange raised by 1 on every slot',
    gates: ['debris-material-data-per-instance'],
    op: add(1, [0]),
  },
  {
    workload: 'vfx/debris-pool',
    view: '@.audit-material',
    change: 'every removal time 1 s later (lifetimes 3 -> 5 s)',
    gates: ['debris-material-data-per-instance', 'debris-lifetime-at-most-4'],
    op: add(1, [1]),
  },
  {
    workload: 'vfx/debris-pool',
    view: '@.audit-material',
    change: 'every removal time 1 s earlier (lifetimes 1 -> 3 s)',
    gates: ['debris-lifetime-at-least-2'],
    op: add(-1, [1]),
  },
  {
    workload: 'vfx/debris-pool',
    view: '@.audit-material',
    change: 'every dissolve threshold 0.01 ahead of the used life fraction',
    gates: ['dissolve-against-remaining-life'],
    op: add(0.01, [2]),
  },
  {
    workload: 'vfx/debris-pool',
    view: '@.debris-environment',
    change: 'an environment term of 0.06 where the seed says 0.05',
    gates: ['debris-environment-0-05'],
    seedValue: { key: 'debris-shading', index: 0, value: 0.06 },
  },
  {
    workload: 'vfx/debris-pool',
    view: '@.debris-fresnel',
    change: 'a flat 0.1 in place of the Fresnel-shaped response',
    gates: ['debris-shading-terms'],
    op: fill(0.1),
  },
  {
    workload: 'vfx/debris-pool',
    view: '@.debris-ao',
    change: 'no fake-AO tint (the AO term equal to the albedo)',
    gates: ['debris-shading-terms'],
    op: copyFrom('@.debris-albedo'),
  },
  {
    workload: 'vfx/debris-pool',
    view: '@.hdr-rerun',
    change: 'the same-seed rerun brightened by 0.01',
    gates: ['seeded-rerun-identical'],
    op: add(0.01),
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.velocity-a',
    change: 'velocity A replaced by velocity B (projection undone)',
    gates: ['projection-reduces-divergence'],
    op: copyFrom('@.velocity-b'),
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.velocity-a',
    change: 'velocity A raised by 1 m/s in x everywhere, solids included',
    gates: ['zero-velocity-in-solids'],
    op: add(1, [0]),
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.dye',
    change: 'dye density 1 everywhere',
    gates: ['no-dye-in-collider', 'dye-stays-in-volume'],
    op: fill(1, [0]),
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-occluded',
    change: 'emission raised by 1 where the occluder covers',
    gates: ['raymarch-ends-at-scene-depth'],
    op: add(1),
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-unoccluded',
    change: 'the fire behind the occluder removed',
    gates: ['fire-behind-occluder'],
    op: scale(0),
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.sdf',
    change: 'no collision margin (0 where the seed says 0.034)',
    gates: ['sdf-distance-matches-formula'],
    seedValue: { key: 'collision', index: 0, value: 0 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.sdf',
    change: 'the baked normals reversed',
    gates: ['sdf-normal-matches-formula'],
    op: scale(-1),
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.dye',
    change: 'dye age 0 everywhere (advection that never ages the dye)',
    gates: ['zero-age-only-where-injected'],
    op: fill(0, [2]),
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.dye',
    change: 'dye age 1 s everywhere (no repeated injection at the emitter)',
    gates: ['repeated-injection-zero-age'],
    op: fill(1, [2]),
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-probe',
    change: 'radiance multiplier 14 where the seed says 14.78',
    gates: ['emission-matches-seed'],
    seedValue: { key: 'radiance', index: 1, value: 14 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-probe',
    change: 'radiance temperature^2 where the seed says temperature^3',
    gates: ['emission-matches-seed'],
    seedValue: { key: 'radiance', index: 0, value: 2 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-probe',
    change: 'self-absorption exp(-crisp) where the seed says exp(-crisp * 2)',
    gates: ['emission-matches-seed'],
    seedValue: { key: 'radiance', index: 3, value: 1 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-probe',
    change: 'density^1 where the seed says crispDensity = density^1.5',
    gates: ['emission-matches-seed'],
    seedValue: { key: 'radiance', index: 5, value: 1 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-probe',
    change: 'temperature normalised by 8.5 where the seed says 10',
    gates: ['emission-matches-seed'],
    seedValue: { key: 'palette', index: 0, value: 8.5 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-probe',
    change: 'tier 1 #ff8000 where the seed says #ff5900',
    gates: ['emission-matches-seed'],
    seedValue: { key: 'palette', index: 1, value: 16744448 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-probe',
    change: 'tier 2 over 0.35 -> 0.50 where the seed says 0.30 -> 0.50',
    gates: ['emission-matches-seed'],
    seedValue: { key: 'palette', index: 5, value: 0.35 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.emission-probe',
    change: 'special colour above mass 0.25 where the seed says 0.1',
    gates: ['emission-matches-seed'],
    seedValue: { key: 'palette', index: 11, value: 0.25 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.jitter-probe',
    change: 'frameId * 0.618034 (the golden ratio conjugate) where the seed says 0.118033988749895',
    gates: ['jitter-matches-seed'],
    seedValue: { key: 'jitter', index: 3, value: 0.618034 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.jitter-probe',
    change: 'IGN weight 0.0671 x 2 where the seed says 0.06711056',
    gates: ['jitter-matches-seed'],
    seedValue: { key: 'jitter', index: 1, value: 0.13422112 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.hdr',
    change: 'an 8 x 4 x 4 workgroup where the seed says 4 x 4 x 4',
    gates: ['workgroups-4x4x4', 'dispatch-ceil-n-over-4'],
    seedValue: { key: 'workgroup', index: 0, value: 8 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.hdr',
    change: "the order stated with dye advection (7) in the projection's place",
    gates: ['nine-step-order'],
    seedValue: { key: 'schedule', index: 4, value: 7 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.hdr',
    change: 'the volume pass at full resolution where the seed says 0.75',
    gates: ['volume-pass-at-0-75'],
    seedValue: { key: 'volume-scale', index: 0, value: 1 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.hdr-bloom',
    change: 'a full-resolution bloom where the seed says half',
    gates: ['bloom-node-as-seed'],
    seedValue: { key: 'bloom', index: 0, value: 1 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.hdr-bloom',
    change: 'bloom strength 0.1 where the seed says 0.01',
    gates: ['bloom-node-as-seed'],
    seedValue: { key: 'bloom', index: 1, value: 0.1 },
  },
  {
    workload: 'vfx/fluid-fire',
    view: '@.hdr-bloom',
    change: 'HDR threshold 1 where the seed says 13',
    gates: ['bloom-node-as-seed'],
    seedValue: { key: 'bloom', index: 3, value: 1 },
  },
  {
    workload: 'vfx/fluid-fire-ellipsoid',
    view: '@.sdf',
    change: 'no collision margin (0 where the seed says 0.034)',
    gates: ['sdf-distance-matches-formula'],
    seedValue: { key: 'collision', index: 0, value: 0 },
  },
  {
    workload: 'vfx/fluid-fire-ellipsoid',
    view: '@.sdf',
    change: 'normal by central differences at 0.5 m where the seed says 0.1 m',
    gates: ['sdf-normal-matches-formula'],
    seedValue: { key: 'collision', index: 1, value: 0.5 },
  },
  {
    workload: 'vfx/fluid-fire-ellipsoid',
    view: '@.velocity-a',
    change: 'velocity A replaced by velocity B (projection undone)',
    gates: ['projection-reduces-divergence'],
    op: copyFrom('@.velocity-b'),
  },
  {
    workload: 'vfx/fluid-fire-ellipsoid',
    view: '@.velocity-a',
    change: 'velocity A raised by 1 m/s in x everywhere, solids included',
    gates: ['zero-velocity-in-solids'],
    op: add(1, [0]),
  },
  {
    workload: 'vfx/fluid-fire-ellipsoid',
    view: '@.pressure-a',
    change: 'pressure A and B exchanged (the projection reads the older field)',
    gates: ['no-stale-pressure'],
    swapWith: '@.pressure-b',
  },
  {
    workload: 'vfx/fluid-fire-ellipsoid',
    view: '@.dye',
    change: 'dye density 1 everywhere',
    gates: ['no-dye-in-collider', 'dye-stays-in-volume'],
    op: fill(1, [0]),
  },
  {
    workload: 'vfx/fluid-fire-edges',
    view: '@.velocity-a',
    change: 'velocity A raised by 1 m/s in x everywhere, solids included',
    gates: ['zero-velocity-in-solids'],
    op: add(1, [0]),
  },
  { workload: 'vfx/fluid-fire-edges', view: '@.dye', change: 'dye density 1 everywhere', gates: ['nothing-injected'], op: fill(1, [0]) },
  {
    workload: 'vfx/fluid-cpu-reference',
    view: '@.divergence',
    change: 'the GPU divergence doubled',
    gates: ['divergence-matches-cpu'],
    op: scale(2, [0]),
  },
  {
    workload: 'vfx/fluid-cpu-reference',
    view: '@.pressure-a',
    change: 'the GPU pressure A doubled',
    gates: ['pressure-matches-cpu'],
    op: scale(2, [0]),
  },
  {
    workload: 'vfx/fluid-cpu-reference',
    view: '@.velocity-a',
    change: 'the GPU velocity A doubled',
    gates: ['velocity-matches-cpu'],
    op: scale(2),
  },
  {
    workload: 'vfx/fluid-cpu-reference',
    view: '@.velocity-a',
    change: 'velocity A raised by 1 m/s in x everywhere, solids included',
    gates: ['zero-velocity-in-solids'],
    op: add(1, [0]),
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'buoyancy 2.0 where the seed says 2.3729',
    gates: ['buoyancy-matches-cpu'],
    seedValue: { key: 'buoyancy-smoke', index: 0, value: 2 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'no smoke weight (0 where the seed says 0.15)',
    gates: ['buoyancy-matches-cpu'],
    seedValue: { key: 'buoyancy-smoke', index: 1, value: 0 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'no velocity damping (0 where the seed says 0.25 /s)',
    gates: ['buoyancy-matches-cpu'],
    seedValue: { key: 'damping-fade', index: 0, value: 0 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'the boundary fade over 0.01 where the seed says 0.02',
    gates: ['buoyancy-matches-cpu', 'turbulence-matches-cpu'],
    seedValue: { key: 'damping-fade', index: 1, value: 0.01 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'simulation speed 1 (a 1/30 s shader step where the seed says 0.05 s)',
    gates: ['buoyancy-matches-cpu', 'turbulence-matches-cpu', 'dye-age-matches-cpu'],
    seedValue: { key: 'shader-step', index: 1, value: 1 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'turbulence frequency 5.82 where the seed says 6.81',
    gates: ['turbulence-matches-cpu'],
    seedValue: { key: 'turbulence', index: 0, value: 5.82 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'no thermal decay (0 where the seed says 0.76)',
    gates: ['turbulence-matches-cpu'],
    seedValue: { key: 'turbulence', index: 1, value: 0 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'band strength 0.1 where the seed says 0.2',
    gates: ['turbulence-matches-cpu'],
    seedValue: { key: 'turbulence', index: 2, value: 0.1 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'the thermal band drifting up (+0.6 where the seed says -0.6)',
    gates: ['turbulence-matches-cpu'],
    seedValue: { key: 'turbulence', index: 3, value: 0.6 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'no thermal z drift (0 where the seed says 0.13)',
    gates: ['turbulence-matches-cpu'],
    seedValue: { key: 'turbulence', index: 4, value: 0 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'no ambient y drift with time (0 where the seed says 0.15)',
    gates: ['turbulence-matches-cpu'],
    seedValue: { key: 'turbulence', index: 5, value: 0 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'no ambient z drift with time (0 where the seed says 0.01)',
    gates: ['turbulence-matches-cpu'],
    seedValue: { key: 'turbulence', index: 6, value: 0 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.velocity-b',
    change: 'the combined band x 0.5 where the seed says x 0.1',
    gates: ['turbulence-matches-cpu'],
    seedValue: { key: 'turbulence', index: 7, value: 0.5 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.dye',
    change: 'density dissipation 1.2 /s where the seed says 1.02',
    gates: ['dye-density-matches-cpu', 'dye-mass-matches-cpu'],
    seedValue: { key: 'dye-decay', index: 0, value: 1.2 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.dye',
    change: 'cooling 0.6 /s where the seed says 0.4831',
    gates: ['dye-temperature-matches-cpu'],
    seedValue: { key: 'dye-decay', index: 1, value: 0.6 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.dye',
    change: 'age reset below density 0.011 where the seed says 0.01',
    gates: ['dye-age-matches-cpu'],
    seedValue: { key: 'dye-decay', index: 2, value: 0.011 },
  },
  {
    workload: 'vfx/fluid-forces-reference',
    view: '@.dye',
    change: 'dye age without the + dt of this step',
    gates: ['dye-age-matches-cpu'],
    op: add(-0.05, [2]),
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.curl-noise',
    change: 'curl multiplier 6.81 (the frequency) where the seed says 5.82',
    gates: ['curl-matches-formula'],
    seedValue: { key: 'curl', index: 2, value: 6.81 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.curl-noise',
    change: 'curl noise frequency 5.82 where the seed says 6.81',
    gates: ['curl-matches-formula'],
    seedValue: { key: 'curl', index: 0, value: 5.82 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.vorticity',
    change: 'vorticity doubled',
    gates: ['vorticity-matches-cpu'],
    op: scale(2),
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.velocity-b',
    change: 'no vorticity confinement (0 where the seed says 7.01)',
    gates: ['velocity-y-matches-cpu', 'pressure-matches-cpu'],
    seedValue: { key: 'vorticity-confinement', index: 0, value: 0 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.velocity-a',
    change: 'no surface friction (0 where the seed says 0.9)',
    gates: ['projected-velocity-matches-cpu', 'velocity-xz-matches-cpu'],
    seedValue: { key: 'collision', index: 3, value: 0 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.velocity-a',
    change: 'a 0.05 m hard boundary where the seed says 0.1 m',
    gates: ['projected-velocity-matches-cpu'],
    seedValue: { key: 'collision', index: 2, value: 0.05 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.pressure-a',
    change: '2 Jacobi iterations where the seed says 4',
    gates: ['pressure-matches-cpu'],
    seedValue: { key: 'pressure-iterations', index: 0, value: 2 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.dye',
    change: 'the teapot multiplier 22 where the broad mesh uses 13',
    gates: ['dye-density-matches-cpu', 'dye-mass-matches-cpu'],
    seedValue: { key: 'emission', index: 4, value: 22 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.dye',
    change: 'emission density 0.85 where the seed says 0.644',
    gates: ['dye-density-matches-cpu', 'dye-mass-matches-cpu'],
    seedValue: { key: 'emission', index: 0, value: 0.85 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.dye',
    change: 'added density over 10 where the seed says over 20',
    gates: ['dye-density-matches-cpu', 'dye-mass-matches-cpu'],
    seedValue: { key: 'emission', index: 1, value: 10 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.dye',
    change: 'emission temperature 10 where the seed says 8.5',
    gates: ['dye-temperature-matches-cpu'],
    seedValue: { key: 'emission', index: 2, value: 10 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.dye',
    change: 'added temperature x 0.1 where the seed says x 0.05',
    gates: ['dye-temperature-matches-cpu'],
    seedValue: { key: 'emission', index: 3, value: 0.1 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.dye',
    change: 'dye age raised by one step (0.05 s)',
    gates: ['dye-age-matches-cpu'],
    op: add(0.05, [2]),
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.sdf',
    change: 'no collision margin (0 where the seed says 0.034)',
    gates: ['sdf-distance-matches-formula'],
    seedValue: { key: 'collision', index: 0, value: 0 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.sdf',
    change: 'normal by central differences at 0.3 m where the seed says 0.1 m',
    gates: ['sdf-normal-matches-formula'],
    seedValue: { key: 'collision', index: 1, value: 0.3 },
  },
  {
    workload: 'vfx/fluid-step-reference',
    view: '@.sdf-velocity',
    change: 'surface velocity halved',
    gates: ['surface-velocity-matches'],
    op: scale(0.5),
  },
  {
    workload: 'vfx/reentry',
    view: '@.shell-masks',
    change: 'the coarse noise band raised by 0.05',
    gates: ['shell-noise-bands'],
    op: add(0.05, [1]),
  },
  { workload: 'vfx/reentry', view: '@.shell-normal', change: 'the shell normals reversed', gates: ['shell-facing-mask'], op: scale(-1) },
  {
    workload: 'vfx/reentry',
    view: '@.shell-core',
    change: 'red and blue of the hot-core emission exchanged',
    gates: ['shell-colour-hierarchy'],
    op: map((_v, c, p, t) => t.data[p * t.channels + 2 - c]!, [0, 2]),
  },
  { workload: 'vfx/reentry', view: '@.haze', change: 'the haze emission doubled', gates: ['haze-opacity-0-28'], op: scale(2) },
  { workload: 'vfx/reentry', view: '@.lobes', change: 'the lobe emission halved', gates: ['lobe-opacity-0-34'], op: scale(0.5) },
  {
    workload: 'vfx/reentry',
    view: '@.shell-core',
    change: 'the hot core lit by 0.01 everywhere, flow-facing or not',
    gates: ['shell-terms-separate-masks'],
    op: add(0.01),
  },
  {
    workload: 'vfx/reentry',
    view: '@.shell-shock',
    change: 'the shock band lit by 0.01 everywhere, off the rim and filaments included',
    gates: ['shell-terms-separate-masks'],
    op: add(0.01),
  },
  {
    workload: 'vfx/reentry',
    view: '@.shell-envelope',
    change: 'the envelope uniform over the shell, not concentrated around the silhouette',
    gates: ['shell-terms-separate-masks'],
    op: fill(0.1),
  },
  {
    workload: 'vfx/reentry',
    view: '@.haze-noise',
    change: "the haze drawn with the core's noise field along the wake (its scale)",
    gates: ['haze-core-noise-scales-differ'],
    op: alongNearestT('@.core-noise', (k, _i, read) => [1, 2].map((c) => read('@.core-noise')[k * 4 + c]!)),
  },
  {
    workload: 'vfx/reentry',
    view: '@.haze-noise-later',
    change: "the haze's noise advancing at the core's speed",
    gates: ['haze-core-noise-speeds-differ'],
    op: alongNearestT('@.core-noise', (k, i, read) =>
      [1, 2].map((c) => read('@.haze-noise')[i * 4 + c]! + read('@.core-noise-later')[k * 4 + c]! - read('@.core-noise')[k * 4 + c]!),
    ),
  },
  {
    workload: 'vfx/reentry',
    view: '@.core-noise',
    change: "the core's fine band replaced by its coarse band",
    gates: ['wake-fine-finer-than-coarse'],
    op: map((_v, _c, p, t) => t.data[p * 4 + 1]!, [2]),
  },
  { workload: 'vfx/reentry', view: '@.core-fades', change: 'no tail fade', gates: ['wake-front-gate-and-tail-fade'], op: fill(1, [2]) },
  { workload: 'vfx/reentry', view: '@.core-fades', change: 'no front gate', gates: ['wake-front-gate-and-tail-fade'], op: fill(1, [1]) },
  {
    workload: 'vfx/reentry',
    view: '@.core-profile',
    change: 'the profile term and Fresnel exchanged',
    gates: ['wake-profile-and-fresnel'],
    op: map((_v, c, p, t) => t.data[p * 4 + 3 - c]!, [1, 2]),
  },
  {
    workload: 'vfx/reentry',
    view: '@.core-envelope-colour',
    change: "the envelope drawn in the core's colour",
    gates: ['wake-colours-separate'],
    op: copyFrom('@.core-core-colour'),
  },
  {
    workload: 'vfx/reentry',
    view: '@.overdraw',
    change: 'the shell counted behind the depth probe as well (as if drawn without depth test)',
    gates: ['depth-modes-in-overdraw'],
    op: map((v, _c, p, t) => (t.data[p * 4 + 2]! >= 0.5 ? 1 : v), [0]),
  },
];
