import { color, fwidth, mix, sin, smoothstep, uv } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { stripeColours } from './palette.ts';

/**
 * A TSL material of this project's own: anti-aliased vertical stripes of two colours on a plate.
 * The service calls the default export once per arm with its context and measures what it returns.
 */

/** The part of the service's module context this graph uses (the page passes more). */
interface Context {
  renderer: THREE.WebGPURenderer;
  arm: { params: Readonly<Record<string, number | string | boolean>> };
  hdrTarget(name: string): THREE.RenderTarget;
  renderTo(target: THREE.RenderTarget, draw: () => void): void;
  scenePass(name: string, target: THREE.RenderTarget): unknown;
}

export default function build(ctx: Context) {
  const stripes = Number(ctx.arm.params.stripes);
  // 0 splits each period evenly between the colours; anything else is the duty-cycle mistake a gate must catch.
  const duty = Number(ctx.arm.params.duty);
  const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
  camera.position.z = 2;
  const plate = new THREE.PlaneGeometry(1.6, 1.6);

  const wave = sin(uv().x.mul(stripes * 2 * Math.PI));
  // One pixel of smoothing, from the screen-space derivative of the wave: no aliasing, no blur.
  const width = fwidth(wave);
  const material = new THREE.MeshBasicNodeMaterial();
  material.colorNode = mix(
    color(...stripeColours.b),
    color(...stripeColours.a),
    smoothstep(width.negate().add(duty), width.add(duty), wave),
  );
  const scene = new THREE.Scene();
  scene.add(new THREE.Mesh(plate, material));

  // Where the plate is: white on transparent black, so gates can take statistics over it.
  const coverageMaterial = new THREE.MeshBasicNodeMaterial();
  coverageMaterial.colorNode = color(1, 1, 1);
  const coverageScene = new THREE.Scene();
  coverageScene.add(new THREE.Mesh(plate, coverageMaterial));

  const colourTarget = ctx.hdrTarget('color');
  const coverageTarget = ctx.hdrTarget('coverage');
  const draw = () => ctx.renderTo(colourTarget, () => ctx.renderer.render(scene, camera));
  return {
    draw,
    views: [
      { name: 'color', role: 'final-linear', target: colourTarget, draw },
      {
        name: 'coverage',
        role: 'mask',
        target: coverageTarget,
        draw: () => ctx.renderTo(coverageTarget, () => ctx.renderer.render(coverageScene, camera)),
      },
    ],
    passes: [ctx.scenePass('stripes', colourTarget)],
    facts: { stripes },
    dispose() {
      plate.dispose();
      material.dispose();
      coverageMaterial.dispose();
      colourTarget.dispose();
      coverageTarget.dispose();
    },
  };
}
