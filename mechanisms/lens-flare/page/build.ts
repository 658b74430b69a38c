import {
  acesFilmicToneMapping,
  asin,
  atan,
  clamp,
  cos,
  dot,
  exp,
  Fn,
  float,
  floor,
  fract,
  max,
  mix,
  normalize,
  screenUV,
  sin,
  smoothstep,
  texture,
  uniform,
  vec2,
  vec3,
  vec4,
} from 'three/tsl';
import * as THREE from 'three/webgpu';
import { BUILT_FACTS } from '../../shared/facts.js';
import { readsBeyond } from '../../shared/page/read-views.js';
import { describeTarget, hdrTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { localizedBloom } from './bloom.js';
import {
  beyondFrame,
  EXTRA_BEADS,
  ellipseDistance,
  fieldSinOf,
  ghostCentre,
  hot,
  IMAGE_GHOSTS,
  layerProfile,
  luma,
  PUPILS,
  RING,
  radialScale,
  sensor,
  star,
} from './optics.js';

type V2 = THREE.Node<'vec2'>;
type V3 = THREE.Node<'vec3'>;

const MODE = { final: 0, flare: 1, hot: 2, field: 3, graded: 4, source: 5, display: 6 } as const;
/** The output transform after the linear HDR graph (seed: ACES filmic tone mapping with exposure 0.92). */
const OUTPUT_EXPOSURE = 0.92;
/** Isolate ids after n pupils (the seed's 12: pupils 0..11, image ghosts 12..15, spectral ring 16, star 17, veil 18); -1 = all. */
const idsAfter = (n: number) => ({
  image: n,
  ring: n + IMAGE_GHOSTS.length,
  star: n + IMAGE_GHOSTS.length + 1,
  veil: n + IMAGE_GHOSTS.length + 2,
});
/** Source UVs (top-origin) of the diagnostic views that read visibility and the source bound: 0.18 UV beyond the frame, and far beyond [-2, 3]. */
const OFF_FRAME_SOURCE = [1.18, 0.5] as const;
const FAR_SOURCE = [4.5, -3.5] as const;
/**
 * Source UV of the ring-fade view: 0.355 UV left of the frame, still visible (1 - 0.355 / 0.36), so the
 * ring centre at t = 1.62 lies 0.030 UV beyond the right edge, inside the seed's 0.02-0.18 fade.
 */
const RING_FADE_SOURCE = [-0.355, 0.5] as const;
/** The equirect panorama texture, width x height: 1024 x 512 keeps the sun's 2-degree disc about 6 texels across. */
const PANORAMA_SIZE = [1024, 512] as const;
/** The known global-chromatic-aberration mistake: the plate's edge offset this large, the ghosts' dispersion gone. */
const SCENE_ABERRATION = 0.01;
/** The pupil whose shape is compared across FOVs: warm 0 (t = 1.62), fully inside the frame here. */
export const SHAPE_PUPIL = 3;

/**
 * Filmic HDR lens flare: a procedural HDR plate (sky, ground, a luminance-3.5 snow patch, an HDR
 * sun) sampled through the seed's panorama-ray reconstruction, then a compositor that extracts
 * the emitter (4-18 gate), places every ghost on mix(sourceUV, centre, t), deforms pupils by the
 * 3D field cosine, adds the spectral ring, source star and veil, and applies the film response.
 * With the `bloom` feature, the seed's three localized bloom nodes respond to the HDR signals before
 * the film stage, and a non-bloom baseline view is kept; without it every view is the raw result.
 */
export const buildLensFlare: ArmBuilder<'lens-flare'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const aspectValue = width / height;
  const camera = new THREE.PerspectiveCamera(graph.fovDeg, aspectValue, 0.1, 100);
  camera.rotation.set((graph.cameraPitchDeg * Math.PI) / 180, 0, 0, 'YXZ');
  camera.updateMatrixWorld();
  const right = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 0);
  const up = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 1);
  const forward = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 2).negate();
  const sunFront = fieldDirection(graph.fieldAngleDeg, graph.rollDeg, right, up, forward);
  const pupilList = graph.ghostFamily === 'extended' ? [...PUPILS, ...EXTRA_BEADS] : PUPILS;
  const ID = idsAfter(pupilList.length);
  const sceneAberration = graph.chromaticAberration === 'scene';
  const tanHalfOf = (fovDeg: number) => Math.tan((fovDeg * Math.PI) / 360);
  // The direction whose projection is the given top-origin UV at the graph's FOV.
  const sunAtUv = ([u, v]: readonly [number, number]) =>
    forward
      .clone()
      .add(right.clone().multiplyScalar((2 * u - 1) * aspectValue * tanHalfOf(graph.fovDeg)))
      .add(up.clone().multiplyScalar((1 - 2 * v) * tanHalfOf(graph.fovDeg)))
      .normalize();
  const sunOffFrame = sunAtUv(OFF_FRAME_SOURCE);
  const sunFar = sunAtUv(FAR_SOURCE);
  const sunRingFade = sunAtUv(RING_FADE_SOURCE);

  const uAspect = uniform(aspectValue);
  const uTanHalf = uniform(1);
  const uRight = uniform(right);
  const uUp = uniform(up);
  const uForward = uniform(forward);
  const uSun = uniform(sunFront.clone());
  const uSunLum = uniform(graph.sunLuminance);
  const uSource = uniform(new THREE.Vector2());
  const uAxis = uniform(new THREE.Vector2(1, 0));
  const uStrength = uniform(graph.strength);
  const uMix = uniform(graph.effectMix);
  const uTime = uniform(graph.timeSeconds);
  const uMode = uniform(MODE.final, 'int');
  const uIsolate = uniform(-1, 'int');

  // The last finite radial direction, kept when the source crosses the optical axis.
  const lastAxis = new THREE.Vector2(1, 0);
  const setView = (fovDeg: number, sun: THREE.Vector3) => {
    const tanHalf = Math.tan((fovDeg * Math.PI) / 360);
    uTanHalf.value = tanHalf;
    uSun.value.copy(sun);
    const s = projectSource(sun, right, up, forward, aspectValue, tanHalf);
    uSource.value.set(s.u, s.v);
    const bu = clampRange(s.u);
    const bv = clampRange(s.v);
    const ax = (bu - 0.5) * aspectValue;
    const ay = bv - 0.5;
    const len = Math.hypot(ax, ay);
    if (len > 1e-6 && Number.isFinite(len)) lastAxis.set(ax / len, ay / len);
    uAxis.value.copy(lastAxis);
  };

  // Pass 0: the procedural HDR panorama as a linear equirect texture whose row 0 is the bottom
  // scanline, as a decoded EXR's is; horizontal sampling repeats, vertical sampling clamps.
  const panoramaTarget = new THREE.RenderTarget(PANORAMA_SIZE[0], PANORAMA_SIZE[1], { type: THREE.HalfFloatType, depthBuffer: false });
  panoramaTarget.texture.name = 'flare-panorama';
  panoramaTarget.texture.wrapS = THREE.RepeatWrapping;
  panoramaTarget.texture.wrapT = THREE.ClampToEdgeWrapping;
  // The sky holds the graph's sun; views that move the source read only the compositor's terms, not the plate.
  const panoramaMaterial = quadMaterial(Fn(() => vec4(panorama(screenUV.x, screenUV.y, uniform(sunFront.clone()), uSunLum), 1))());
  const panoramaQuad = new THREE.QuadMesh(panoramaMaterial);
  let panoramaDrawn = false;

  // Pass 1: the HDR plate through the panorama-ray reconstruction (top-origin screen UV).
  const plate = Fn(() => {
    const uv = screenUV;
    const ndc = vec2(uv.x.mul(2).sub(1), float(1).sub(uv.y.mul(2)));
    const ray = normalize(uForward.add(uRight.mul(ndc.x.mul(uAspect).mul(uTanHalf))).add(uUp.mul(ndc.y.mul(uTanHalf))));
    const longitude = atan(ray.x, ray.z.negate());
    const latitude = asin(clamp(ray.y, -1, 1));
    const panoU = fract(longitude.div(2 * Math.PI).add(0.5));
    const panoVTop = float(0.5).sub(latitude.div(Math.PI));
    // The EXR row inversion, once, at sample time (the known mistake leaves it out: the panorama upside down).
    const textureV = graph.panoramaRows === 'not-inverted' ? panoVTop : float(1).sub(panoVTop);
    return vec4(texture(panoramaTarget.texture, vec2(panoU, textureV)).rgb, 1);
  });
  const plateMaterial = quadMaterial(plate());
  const plateQuad = new THREE.QuadMesh(plateMaterial);
  const drawPlate = () => {
    if (!panoramaDrawn) {
      panoramaDrawn = true;
      renderer.setRenderTarget(panoramaTarget);
      panoramaQuad.render(renderer);
    }
    renderer.setRenderTarget(plateTarget);
    plateQuad.render(renderer);
  };
  const plateTarget = hdrTarget(width, height, 'flare-plate');
  const plateAt = (uv: V2) => texture(plateTarget.texture, uv).rgb;

  // Localized bloom only where the arm declares it: the flare signal is rendered first, bloomed, then added before film.
  const flareSignal = hdrTarget(width, height, 'flare-signal');
  const localBloom = arm.features.includes('bloom')
    ? localizedBloom(renderer, plateTarget.texture, flareSignal.texture, width, height, graph.bloomResolutionScale)
    : null;
  const uBloom = uniform(1);

  // Pass 2: the compositor.
  const composite = Fn(() => {
    const uv = screenUV;
    const p = sensor(uv, uAspect);
    const facing = smoothstep(0.015, 0.12, dot(uSun, uForward));
    const frameFade = clamp(float(1).sub(beyondFrame(uSource).div(0.36)), 0, 1);
    const visibility = graph.visibility === 'frame-only' ? frameFade : facing.mul(frameFade);
    // Bounded after visibility is evaluated.
    const source = clamp(uSource, -2, 3);
    const sourceSensor = sensor(source, uAspect);
    const fieldCos =
      graph.deformation === 'screen-radius' ? clamp(float(1).sub(sourceSensor.length()), 0, 1) : clamp(dot(uSun, uForward), 0, 1);
    const fieldSin = fieldSinOf(fieldCos);
    // The mistake normalises (source - centre) in the shader: on the axis that is normalize(0) = NaN.
    const axis = graph.axisDirection === 'normalize-zero' ? normalize(sourceSensor) : uAxis;
    const energy = hot(uSunLum).mul(visibility).mul(uStrength);
    const keep = (id: number) => uIsolate.equal(-1).or(uIsolate.equal(id)).select(float(1), float(0));

    let pupils: V3 = vec3(0);
    pupilList.forEach((pupil, i) => {
      const d = p.sub(sensor(ghostCentre(source, pupil.t), uAspect));
      let shape: THREE.Node<'float'> = float(0);
      for (const layer of pupil.layers) {
        const e = ellipseDistance(d, axis, radialScale(fieldCos).mul(layer.radius), float(layer.radius));
        shape = shape.add(layerProfile(e, layer.kind).mul(layer.weight));
      }
      pupils = pupils.add(
        vec3(...pupil.colour)
          .mul(max(shape, 0))
          .mul(keep(i).mul(pupil.gain)),
      );
    });
    pupils = pupils.mul(energy);

    let image: V3 = vec3(0);
    IMAGE_GHOSTS.forEach((g, j) => {
      // Radial warp by k about the centre: the highlight lands at centre + (source - centre) * k.
      const hotAt = (k: number) => {
        const w = vec2(0.5).add(uv.sub(0.5).div(k));
        const inside = beyondFrame(w).equal(0).select(float(1), float(0));
        return hot(luma(plateAt(w))).mul(inside);
      };
      const dispersion = sceneAberration ? 0 : g.dispersion;
      const rgb = vec3(hotAt(g.k - dispersion).mul(g.weights[0]), hotAt(g.k).mul(g.weights[1]), hotAt(g.k + dispersion).mul(g.weights[2]));
      image = image.add(rgb.mul(keep(ID.image + j)));
    });
    image = image.mul(visibility).mul(uStrength);

    const ringCentre = ghostCentre(source, RING.t);
    const ringD = p.sub(sensor(ringCentre, uAspect));
    const spread = fieldSin.mul(RING.spread);
    const ringRadii = [spread.add(RING.radius), float(RING.radius), max(float(RING.minBlue), float(RING.radius).sub(spread))];
    const ringRgb = ringRadii.map((r, c) => {
      const e = ellipseDistance(ringD, axis, radialScale(fieldCos).mul(r), r);
      return exp(e.sub(1).div(RING.widths[c]!).pow(2).negate());
    });
    const ringFade = float(1).sub(smoothstep(RING.fade[0], RING.fade[1], beyondFrame(ringCentre)));
    const ring = vec3(ringRgb[0]!, ringRgb[1]!, ringRgb[2]!).mul(ringFade).mul(energy).mul(RING.gain).mul(keep(ID.ring));

    const toSource = p.sub(sourceSensor);
    const starRgb = vec3(1, 0.96, 0.9).mul(star(toSource)).mul(energy).mul(keep(ID.star));
    const veil = vec3(1, 0.93, 0.85)
      .mul(exp(dot(toSource, toSource).mul(-6)))
      .mul(energy)
      .mul(0.004)
      .mul(keep(ID.veil));
    const flare = pupils.add(image).add(ring).add(starRgb).add(veil);

    const raw = plateAt(uv);
    const graded = gradePlate(uv, plateAt, sceneAberration ? SCENE_ABERRATION : 0.00042);
    const bloomed = localBloom ? texture(localBloom.target.texture, uv).rgb.mul(uBloom) : vec3(0);
    const final = film(graded.add(flare.mul(uMix)).add(bloomed), uv, p, uTime);
    const hotMask = vec3(hot(luma(raw)));
    // three's typings leave the tone-mapping Fn's result untyped; it is the vec3 of its layout.
    const display = acesFilmicToneMapping(final, float(OUTPUT_EXPOSURE)) as V3;
    // Diagnostic: radial field direction, field cosine and source visibility.
    const field = vec4(axis, fieldCos, visibility);
    // Diagnostic: the bounded source UV, field sine and visibility.
    const sourceView = vec4(source, fieldSin, visibility);
    return uMode
      .equal(MODE.field)
      .select(
        field,
        uMode
          .equal(MODE.source)
          .select(
            sourceView,
            vec4(
              uMode
                .equal(MODE.flare)
                .select(
                  flare,
                  uMode
                    .equal(MODE.hot)
                    .select(hotMask, uMode.equal(MODE.graded).select(graded, uMode.equal(MODE.display).select(display, final))),
                ),
              1,
            ),
          ),
      );
  });
  const compositeMaterial = quadMaterial(composite());
  const compositeQuad = new THREE.QuadMesh(compositeMaterial);
  const seedQuads = localBloom ? (['source', 'halo'] as const).map((k) => ({ k, material: quadMaterial(localBloom.seeds[k]) })) : [];

  const targets: THREE.RenderTarget[] = [plateTarget];
  const composeInto = (target: THREE.RenderTarget, mode: number, isolate: number) => {
    uMode.value = mode;
    uIsolate.value = isolate;
    renderer.setRenderTarget(target);
    compositeQuad.render(renderer);
  };
  type ViewOpts = {
    mode: number;
    isolate?: number;
    fovDeg?: number;
    sun?: THREE.Vector3;
    plateOnly?: boolean;
    bloom?: 'on' | 'off' | 'only';
    effectMix?: number;
  };
  const view = (name: string, role: string, opts: ViewOpts): ReadbackView => {
    const target = opts.plateOnly ? plateTarget : opts.bloom === 'only' ? localBloom!.target : hdrTarget(width, height, `flare-${name}`);
    if (!opts.plateOnly && opts.bloom !== 'only') targets.push(target);
    const draw = () => {
      setView(opts.fovDeg ?? graph.fovDeg, opts.sun ?? sunFront);
      drawPlate();
      if (opts.plateOnly) return;
      if (localBloom && (opts.bloom === 'on' || opts.bloom === 'only')) {
        composeInto(flareSignal, MODE.flare, -1);
        localBloom.draw();
        if (opts.bloom === 'only') return;
      }
      uBloom.value = opts.bloom === 'on' ? 1 : 0;
      uMix.value = opts.effectMix ?? graph.effectMix;
      composeInto(target, opts.mode, opts.isolate ?? -1);
      uMix.value = graph.effectMix;
      // The plate target is shared: a view at another FOV leaves the arm's own plate there again for
      // the plate view, which an arm read back without redrawing (an extreme) reads as last drawn.
      if (opts.fovDeg !== undefined && opts.fovDeg !== graph.fovDeg) {
        setView(graph.fovDeg, sunFront);
        drawPlate();
      }
    };
    return { name, role, target, texelType: 'float16', draw };
  };
  const main = view('hdr', 'final-hdr', { mode: MODE.final, bloom: 'on' });
  const seedViews: ReadbackView[] = seedQuads.map(({ k, material }) => {
    const target = hdrTarget(width, height, `flare-bloom-seed-${k}`);
    targets.push(target);
    const quad = new THREE.QuadMesh(material);
    const draw = () => {
      setView(graph.fovDeg, sunFront);
      drawPlate();
      renderer.setRenderTarget(target);
      quad.render(renderer);
    };
    return { name: `bloom-seed-${k}`, role: `diagnostic.${k}-bloom-seed`, target, texelType: 'float16', draw };
  });
  // A sweep's arms are read on their final HDR view only (the plan's readViews): no diagnostics to build.
  const scoredOnly = !readsBeyond(arm, main.name);
  // An extreme's gates count non-finite and over-range values only. Every flare term is non-negative
  // and an isolated element keeps the others as term x 0 (NaN or Inf stays NaN), so each view isolating
  // one element at the arm's own source and FOV holds a non-finite or over-range value only where
  // flare-only does: those views are the ghost and FOV-A shape views, read on the primary arm alone.
  const isolatesAtOwnSource = arm.role !== 'extreme';
  const views: ReadbackView[] = scoredOnly
    ? [main]
    : [
        main,
        ...(localBloom
          ? [
              view('no-bloom', 'diagnostic.non-bloom-baseline', { mode: MODE.final, bloom: 'off' }),
              view('bloom', 'diagnostic.bloom-contribution', { mode: MODE.final, bloom: 'only' }),
              ...seedViews,
            ]
          : []),
        view('display', 'diagnostic.aces-filmic-output', { mode: MODE.display, bloom: 'on' }),
        view('plate', 'diagnostic.hdr-plate-without-flare', { mode: MODE.final, plateOnly: true }),
        view('hot-mask', 'diagnostic.highlight-extraction-mask', { mode: MODE.hot }),
        view('graded-plate', 'diagnostic.graded-plate-before-composition', { mode: MODE.graded }),
        view('flare-only', 'diagnostic.flare-on-black', { mode: MODE.flare }),
        view('field-basis', 'diagnostic.radial-direction-field-cosine-visibility', { mode: MODE.field }),
        view('source', 'diagnostic.source-uv-field-sine-visibility', { mode: MODE.source }),
        view('source-off-frame', 'diagnostic.source-uv-visibility-source-off-frame', { mode: MODE.source, sun: sunOffFrame }),
        view('source-far', 'diagnostic.source-uv-visibility-source-far', { mode: MODE.source, sun: sunFar }),
        view('ring-off-frame', 'diagnostic.spectral-ring-centre-beyond-frame', { mode: MODE.flare, isolate: ID.ring, sun: sunRingFade }),
        view('mix-zero', 'diagnostic.final-output-effect-mix-zero', { mode: MODE.final, bloom: 'off', effectMix: 0 }),
        view('flare-behind', 'diagnostic.flare-on-black-source-behind-camera', { mode: MODE.flare, sun: sunFront.clone().negate() }),
        ...(isolatesAtOwnSource
          ? [
              view('shape-fov-a', `diagnostic.pupil-${SHAPE_PUPIL}-at-fov-${graph.fovDeg}`, {
                mode: MODE.flare,
                isolate: SHAPE_PUPIL,
                fovDeg: graph.fovDeg,
              }),
            ]
          : []),
        view('shape-fov-b', `diagnostic.pupil-${SHAPE_PUPIL}-at-fov-${graph.compareFovDeg}`, {
          mode: MODE.flare,
          isolate: SHAPE_PUPIL,
          fovDeg: graph.compareFovDeg,
        }),
        ...(isolatesAtOwnSource
          ? Array.from({ length: ID.veil + 1 }, (_, i) =>
              view(`ghost-${String(i).padStart(2, '0')}`, `diagnostic.ghost-element-${i}`, { mode: MODE.flare, isolate: i }),
            )
          : []),
      ];
  setView(graph.fovDeg, sunFront);
  const builtSource = { u: uSource.value.x, v: uSource.value.y };
  const facts: Record<string, number> = {
    [BUILT_FACTS.cameraFovRad]: (graph.fovDeg * Math.PI) / 180,
    'built.compare-fov-rad': (graph.compareFovDeg * Math.PI) / 180,
    [BUILT_FACTS.aspect]: aspectValue,
    'built.sun-x': sunFront.x,
    'built.sun-y': sunFront.y,
    'built.sun-z': sunFront.z,
    'built.sun-off-frame-x': sunOffFrame.x,
    'built.sun-off-frame-y': sunOffFrame.y,
    'built.sun-off-frame-z': sunOffFrame.z,
    'built.sun-far-x': sunFar.x,
    'built.sun-far-y': sunFar.y,
    'built.sun-far-z': sunFar.z,
    'built.sun-ring-fade-x': sunRingFade.x,
    'built.sun-ring-fade-y': sunRingFade.y,
    'built.sun-ring-fade-z': sunRingFade.z,
    'built.source-u': builtSource.u,
    'built.source-v': builtSource.v,
    'built.pupil-centres': pupilList.length,
    'built.shape-pupil': SHAPE_PUPIL,
    'built.panorama-wrap-s-repeat': panoramaTarget.texture.wrapS === THREE.RepeatWrapping ? 1 : 0,
    'built.panorama-wrap-t-clamp': panoramaTarget.texture.wrapT === THREE.ClampToEdgeWrapping ? 1 : 0,
    ...localBloom?.facts,
  };
  [right, up, forward].forEach((v, c) =>
    ['x', 'y', 'z'].forEach((a, r) => (facts[`built.camera-${['right', 'up', 'forward'][c]}-${a}`] = v.getComponent(r))),
  );

  return {
    draw: main.draw,
    views,
    passes: () => [
      { name: 'flare-panorama', kind: 'fullscreen', attachments: describeTarget(panoramaTarget, () => ['output']) },
      { name: 'flare-plate', kind: 'fullscreen', attachments: describeTarget(plateTarget, () => ['output']) },
      {
        name: 'flare-composite',
        kind: 'fullscreen',
        attachments: targets.filter((t) => t !== plateTarget).flatMap((t) => describeTarget(t, () => ['output'])),
      },
      ...(localBloom
        ? [{ name: 'flare-signal', kind: 'fullscreen', attachments: describeTarget(flareSignal, () => ['bloom']) }, ...localBloom.passes()]
        : []),
    ],
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const t of targets) t.dispose();
      flareSignal.dispose();
      localBloom?.dispose();
      plateMaterial.dispose();
      panoramaMaterial.dispose();
      panoramaTarget.dispose();
      compositeMaterial.dispose();
      for (const q of seedQuads) q.material.dispose();
    },
  };
};

function quadMaterial(node: THREE.Node): THREE.NodeMaterial {
  const m = new THREE.NodeMaterial();
  m.fragmentNode = node;
  m.depthTest = false;
  m.depthWrite = false;
  return m;
}

/** Source direction at field angle a from forward, rotated by roll around it (0 = right, 90 = up). */
export function fieldDirection(
  angleDeg: number,
  rollDeg: number,
  right: THREE.Vector3,
  up: THREE.Vector3,
  forward: THREE.Vector3,
): THREE.Vector3 {
  const a = (angleDeg * Math.PI) / 180;
  const r = (rollDeg * Math.PI) / 180;
  return forward
    .clone()
    .multiplyScalar(Math.cos(a))
    .add(right.clone().multiplyScalar(Math.sin(a) * Math.cos(r)))
    .add(up.clone().multiplyScalar(Math.sin(a) * Math.sin(r)))
    .normalize();
}

/** Top-origin source UV by perspective division; behind the camera it mirrors, as a plain projection does. */
export function projectSource(
  sun: THREE.Vector3,
  right: THREE.Vector3,
  up: THREE.Vector3,
  forward: THREE.Vector3,
  aspect: number,
  tanHalf: number,
): { u: number; v: number } {
  const z = sun.dot(forward);
  const zs = Math.abs(z) < 1e-9 ? (z < 0 ? -1e-9 : 1e-9) : z;
  return { u: 0.5 + (0.5 * sun.dot(right)) / (zs * aspect * tanHalf), v: 0.5 - (0.5 * sun.dot(up)) / (zs * tanHalf) };
}

const clampRange = (x: number) => Math.min(3, Math.max(-2, x));

/**
 * The procedural HDR panorama at (panoU, textureV), textureV = 1 - top-origin panoV (row 0 the bottom
 * scanline): sky, ground, a snow patch below the gate, the sun.
 */
function panorama(u: THREE.Node<'float'>, textureV: THREE.Node<'float'>, sun: V3, sunLuminance: THREE.Node<'float'>): V3 {
  const lat = textureV.sub(0.5).mul(Math.PI);
  const lon = u.sub(0.5).mul(2 * Math.PI);
  const dir = vec3(sin(lon).mul(cos(lat)), sin(lat), cos(lon).mul(cos(lat)).negate());
  const sky = mix(vec3(1.55, 1.65, 1.85), vec3(0.3, 0.5, 0.95), smoothstep(0, 0.9, lat));
  const ground = vec3(0.22, 0.2, 0.17);
  const base = mix(ground, sky, smoothstep(-0.02, 0.02, lat));
  // Snow: luminance about 3.5, bright but below the 4-18 extraction gate.
  const snowMask = smoothstep(-0.3, -0.27, lat)
    .mul(smoothstep(-0.05, -0.08, lat))
    .mul(smoothstep(-0.5, -0.45, lon))
    .mul(smoothstep(-0.08, -0.13, lon));
  const withSnow = mix(base, vec3(3.4, 3.5, 3.7), snowMask);
  // Chord length ~ angle near the sun; acos(dot) loses the sun disc to trig rounding on SwiftShader.
  const theta = dir.sub(sun).length();
  const disc = float(1).sub(smoothstep((0.7 * Math.PI) / 180, (1.0 * Math.PI) / 180, theta));
  const aureole = exp(theta.div(0.05).negate()).mul(1.5);
  return withSnow.add(vec3(1, 0.95, 0.88).mul(disc.mul(sunLuminance))).add(vec3(1, 0.9, 0.75).mul(aureole));
}

/** Plate before composition: the edge chromatic offset (the seed's 0.00042), gain 0.79, saturation 0.92, channel gain. */
function gradePlate(uv: V2, plateAt: (uv: V2) => V3, edgeOffset: number): V3 {
  const shift = uv.sub(0.5).mul(edgeOffset / 0.5);
  const c = vec3(plateAt(uv.add(shift)).r, plateAt(uv).g, plateAt(uv.sub(shift)).b).mul(0.79);
  return mix(vec3(luma(c)), c, 0.92).mul(vec3(1.07, 0.985, 0.9));
}

/**
 * Film response on linear HDR with the seed's transitions; the depth of each step (shadow 0.9,
 * warm tint, shoulder compression) is authored. Grain on a 1919 x 1087 grid drifting
 * (43.17, 17.71) texels/s, amplitude 0.0052 below the 1.5-5.2 luminance fade.
 */
function film(c: V3, uv: V2, p: V2, time: THREE.Node<'float'>): V3 {
  const l = luma(c);
  const shadow = c.mul(mix(0.9, 1, smoothstep(0.08, 0.58, l)));
  const warm = shadow.mul(mix(vec3(1), vec3(1.05, 1, 0.93), smoothstep(0.18, 1.8, l)));
  const shoulder = mix(warm, warm.div(warm.mul(0.35).add(1)), smoothstep(0.55, 3.2, l));
  const print = shoulder.mul(mix(1, 0.72, smoothstep(1, 4, l)));
  const desat = mix(print, vec3(luma(print)), smoothstep(0.75, 4.6, l).mul(0.15));
  const vignette = desat.mul(float(1).sub(smoothstep(0.22, 0.8, dot(p, p)).mul(0.11)));
  const cell = floor(uv.mul(vec2(1919, 1087)).add(vec2(43.17, 17.71).mul(time)));
  const grain = fract(sin(dot(cell, vec2(12.9898, 78.233))).mul(43758.5453)).sub(0.5);
  return max(vignette.add(grain.mul(0.0052).mul(float(1).sub(smoothstep(1.5, 5.2, l)))), 0);
}
