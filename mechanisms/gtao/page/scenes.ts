import { float, length, max, min, positionWorld, vec3, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import type { GraphOf } from '../../shared/page/types.js';
import { AO_REGION, AO_SCENE, type AoRegion } from '../probe-views.js';

/** A GTAO test scene: what is drawn, which region each mesh belongs to, and what occludes. */
export interface AoScene {
  scene: THREE.Scene;
  camera: THREE.PerspectiveCamera;
  meshes: { mesh: THREE.Mesh; region: AoRegion }[];
  /** Distance from the camera to the nearest mesh's bounds: where one pixel covers the least world. */
  nearest: number;
  /** World AABBs of everything that can occlude a receiver (opaque or transparent), for the distance channel. */
  occluders: THREE.Box3[];
  /** A second camera pose, far from the first: the camera-cut test jumps to it. */
  cutPose: { position: THREE.Vector3; target: THREE.Vector3 };
  dispose(): void;
}

type GtaoGraph = GraphOf<'gtao'>;

const grey = () => new THREE.MeshStandardNodeMaterial({ color: 0xb0b0b0, roughness: 0.9 });
const orange = () => new THREE.MeshStandardNodeMaterial({ color: 0xc08040, roughness: 0.7 });

/** Lights of a variant: the scene's own hemisphere + sun, only the sun, or none (emission only). */
function light(scene: THREE.Scene, kind: 'hemisphere-sun' | 'sun-only' | 'none'): void {
  if (kind === 'none') return;
  if (kind === 'hemisphere-sun') scene.add(new THREE.HemisphereLight(0xdde8ff, 0x404040, 1.5));
  const sun = new THREE.DirectionalLight(0xffffff, kind === 'sun-only' ? 2.5 : 1.5);
  sun.position.set(2, 4, 3);
  scene.add(sun);
}

/** Emission only: the same albedo, no light, an emissive term AO must leave alone. */
function emissive(m: THREE.MeshStandardNodeMaterial, hex: number): THREE.MeshStandardNodeMaterial {
  m.emissive = new THREE.Color(hex);
  m.emissiveIntensity = 1;
  return m;
}

export function buildAoScene(graph: GtaoGraph, aspect: number): AoScene {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0.35, 0.45, 0.6);
  const meshes: AoScene['meshes'] = [];
  const add = (mesh: THREE.Mesh, region: AoRegion) => {
    scene.add(mesh);
    meshes.push({ mesh, region });
    return mesh;
  };
  const lookAt = new THREE.Vector3(0, 0.5, -0.6);
  const eye = new THREE.Vector3(2.2, 1.8, 3.2);
  const emissiveOnly = graph.scene === 'emissive-only';

  if (graph.scene === 'open-plane') {
    // Nothing within any radius of the plane: visibility must stay ~1.
    const plane = add(new THREE.Mesh(new THREE.PlaneGeometry(40, 40), grey()), AO_REGION.receiver);
    plane.rotation.x = -Math.PI / 2;
    light(scene, 'hemisphere-sun');
    eye.set(0, 1.6, 3);
    lookAt.set(0, 0, -3);
  } else {
    // The wall-receiver geometry every other variant shares: floor, wall, a box against the wall.
    const floor = add(
      new THREE.Mesh(new THREE.PlaneGeometry(AO_SCENE.floorSize, AO_SCENE.floorSize), emissiveOnly ? emissive(grey(), 0x606060) : grey()),
      AO_REGION.receiver,
    );
    floor.rotation.x = -Math.PI / 2;
    const wall = add(
      new THREE.Mesh(new THREE.BoxGeometry(...AO_SCENE.wall.size), emissiveOnly ? emissive(grey(), 0x505560) : grey()),
      AO_REGION.occluder,
    );
    wall.position.set(...AO_SCENE.wall.center);
    const box = add(
      new THREE.Mesh(new THREE.BoxGeometry(...AO_SCENE.box.size), emissiveOnly ? emissive(orange(), 0xa05020) : orange()),
      AO_REGION.occluder,
    );
    box.position.set(...AO_SCENE.box.center);
    if (graph.scene === 'transparent-receiver') {
      // Opacity 1 so it looks opaque: only its material flag differs, and builtinAOContext skips it.
      const clear = new THREE.MeshStandardNodeMaterial({ color: 0x40a0c0, roughness: 0.7, transparent: true, opacity: 1 });
      const tbox = add(new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), clear), AO_REGION.transparent);
      tbox.position.set(-1.2, 0.5, -0.5);
    }
    if (graph.scene === 'smooth-sphere') {
      // Vertex normals interpolate across 12 x 8 facets: only the depth buffer sees the facets.
      const sphere = add(new THREE.Mesh(new THREE.SphereGeometry(0.45, 12, 8), grey()), AO_REGION.curved);
      sphere.position.set(-0.9, 0.45, 0.3);
    }
    if (graph.scene === 'thin-silhouette') {
      // Thin slats floating far in front of the crease: a depth edge of ~3 units, beyond any radius.
      for (let i = 0; i < 3; i++) {
        const slat = add(new THREE.Mesh(new THREE.BoxGeometry(0.04, 1.4, 0.04), orange()), AO_REGION.foreground);
        slat.position.set(0.9 + i * 0.25, 1.45, 1.7 - i * 0.1);
      }
    }
    light(scene, graph.scene === 'direct-only' ? 'sun-only' : emissiveOnly ? 'none' : 'hemisphere-sun');
  }

  if (graph.camera === 'grazing') {
    // A few degrees above the receiver: depth slopes are steep, reconstructions are stressed.
    eye.set(eye.x * 1.2, 0.15, eye.z * 1.2);
    lookAt.set(lookAt.x, 0.05, lookAt.z);
  }
  if (graph.camera === 'screen-edge') {
    // In the plane of the box's right face and looking along -z: that plane projects to the middle column.
    eye.set(AO_SCENE.boxRightX, 1.3, 2.6);
    lookAt.set(AO_SCENE.boxRightX, 0.2, -0.5);
  }
  if (!(graph.near < graph.far)) throw new Error(`camera near ${graph.near} must be below far ${graph.far}`);
  const camera = new THREE.PerspectiveCamera(50, aspect, graph.near, graph.far);
  camera.position.copy(eye);
  camera.lookAt(lookAt);
  if (graph.camera === 'screen-edge') setEdgeWindow(camera, aspect, 'centre');
  scene.updateMatrixWorld(true);
  const occluders = meshes
    .filter((m) => m.region === AO_REGION.occluder || m.region === AO_REGION.transparent)
    .map((m) => new THREE.Box3().setFromObject(m.mesh));
  const cutPose = { position: new THREE.Vector3(-2.6, 1.2, 2.4), target: new THREE.Vector3(0.2, 0.4, -0.8) };
  const nearest = Math.min(...meshes.map((m) => new THREE.Box3().setFromObject(m.mesh).distanceToPoint(camera.position)));
  return {
    scene,
    camera,
    meshes,
    nearest,
    occluders,
    cutPose,
    dispose() {
      for (const { mesh } of meshes) {
        mesh.geometry.dispose();
        (mesh.material as THREE.Material).dispose();
      }
    },
  };
}

/**
 * Per-mesh materials for the `geometry` view: region code, distance from a receiver point to the
 * nearest occluder AABB (|max(|p - c| - h, 0)|), world x and z.
 */
export function geometryMaterials(s: AoScene): Map<THREE.Mesh, THREE.Material> {
  const out = new Map<THREE.Mesh, THREE.Material>();
  for (const { mesh, region } of s.meshes) {
    let distance: THREE.Node<'float'> = float(-1);
    if (region === AO_REGION.receiver && s.occluders.length > 0) {
      const d = s.occluders.map((b) => {
        const c = b.getCenter(new THREE.Vector3());
        const h = b.getSize(new THREE.Vector3()).multiplyScalar(0.5);
        return length(
          max(
            positionWorld
              .sub(vec3(c.x, c.y, c.z))
              .abs()
              .sub(vec3(h.x, h.y, h.z)),
            vec3(0),
          ),
        );
      });
      distance = d.reduce((a, b) => min(a, b));
    } else if (region === AO_REGION.receiver) {
      distance = float(1e4);
    }
    const m = new THREE.MeshBasicNodeMaterial({ side: (mesh.material as THREE.Material).side });
    m.fragmentNode = vec4(float(region), distance, positionWorld.x, positionWorld.z);
    out.set(mesh, m);
  }
  return out;
}

/** Scramble every mesh's uv attribute in place (a fixed hash); returns the restore. */
export function scrambleUvs(s: AoScene): () => void {
  const saved: [THREE.BufferAttribute, Float32Array][] = [];
  for (const { mesh } of s.meshes) {
    const uvAttr = mesh.geometry.getAttribute('uv') as THREE.BufferAttribute | undefined;
    if (!uvAttr) continue;
    const original = (uvAttr.array as Float32Array).slice();
    saved.push([uvAttr, original]);
    const a = uvAttr.array as Float32Array;
    for (let i = 0; i < a.length; i++) a[i] = Math.abs(Math.sin((i + 1) * 12.9898) * 43758.5453) % 1;
    uvAttr.needsUpdate = true;
  }
  return () => {
    for (const [attr, original] of saved) {
      (attr.array as Float32Array).set(original);
      attr.needsUpdate = true;
    }
  };
}

/**
 * The `screen-edge` frame of aspect `aspect`: a window of a view twice as wide (square pixels),
 * `centre`d on the box's face or moved to the `edge` (its left edge on that face). The projection
 * three builds from the view offset is the one the depth pass, GTAO and the lit pass all use.
 */
export function setEdgeWindow(camera: THREE.PerspectiveCamera, aspect: number, at: 'centre' | 'edge'): void {
  camera.aspect = 2 * aspect;
  camera.setViewOffset(2 * aspect, 1, at === 'centre' ? aspect / 2 : aspect, 0, aspect, 1);
}
