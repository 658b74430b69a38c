import * as THREE from 'three/webgpu';

/** One wake tube's shape, in the wake's own frame (x right, y up, z forward; the tube trails along -z). */
export interface WakeShape {
  radialSegments: number;
  longitudinalSegments: number;
  /** Capsule profile: total length along x and cap radius. */
  profileLength: number;
  profileRadius: number;
  trailLength: number;
  expansion: number;
}

/**
 * A capsule-profile tube (seed: wake construction). Ring j of L is at t = j / L, vertex i of R at
 * theta = 2 pi i / R; the profile is a stadium whose caps sit on either end of its straight part:
 *   z = -trailLength * t, radial spread 1 + t^1.24 * expansion, axial spread 1 + 0.1 t,
 *   profile turbulence 1 + sin(theta * 3.3 + t * 8.7) * 0.1 * t.
 * Vertex (i, j) is at index j * (R + 1) + i; uv is (i / R, t).
 */
export function wakeGeometry(s: WakeShape): THREE.BufferGeometry {
  const R = s.radialSegments;
  const L = s.longitudinalSegments;
  const straight = Math.max(s.profileLength / 2 - s.profileRadius, 0);
  const position = new Float32Array((R + 1) * (L + 1) * 3);
  const uv = new Float32Array((R + 1) * (L + 1) * 2);
  for (let j = 0; j <= L; j++) {
    const t = j / L;
    const radial = 1 + t ** 1.24 * s.expansion;
    const axial = 1 + 0.1 * t;
    for (let i = 0; i <= R; i++) {
      const theta = (2 * Math.PI * i) / R;
      const turbulence = 1 + Math.sin(theta * 3.3 + t * 8.7) * 0.1 * t;
      const cap = Math.cos(theta) >= 0 ? straight : -straight;
      const k = j * (R + 1) + i;
      position[k * 3] = (cap * axial + s.profileRadius * radial * Math.cos(theta)) * turbulence;
      position[k * 3 + 1] = s.profileRadius * radial * Math.sin(theta) * turbulence;
      position[k * 3 + 2] = -s.trailLength * t;
      uv[k * 2] = i / R;
      uv[k * 2 + 1] = t;
    }
  }
  const index: number[] = [];
  for (let j = 0; j < L; j++) {
    for (let i = 0; i < R; i++) {
      const a = j * (R + 1) + i;
      const b = a + R + 1;
      index.push(a, b, a + 1, a + 1, b, b + 1);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(position, 3));
  g.setAttribute('uv', new THREE.BufferAttribute(uv, 2));
  g.setIndex(index);
  g.computeVertexNormals();
  return g;
}
