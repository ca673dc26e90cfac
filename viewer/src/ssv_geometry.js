// The true shape of a swept-sphere volume (1): the convex hull of its generating points grown by
// its radius, i.e. the Minkowski sum hull(P) + sphere(r). Built as the convex hull of the points
// p_i + r s_k over unit directions s_k of a subdivided icosahedron: every such point lies on the
// volume's surface, so the mesh is an inscribed approximation: its faces lie at most 0.8 % of r
// inside the true surface at detail 5 (0.5 mm for r = 6 cm; 362 directions), 1.8 % at detail 3
// (162 directions), measured as 1 - min face-plane distance of the unit polyhedron. One point gives a sphere, two a capsule, coplanar points a rounded polygon,
// others a rounded polytope. The normal at p_i + r s_k is s_k exactly, which shades it smoothly.
import * as THREE from 'three';
import { ConvexHull } from 'three/examples/jsm/math/ConvexHull.js';

const directionCache = new Map();

/** Unique unit vertex directions of an icosahedron subdivided `detail` times. */
export function sphereDirections(detail) {
  if (directionCache.has(detail)) return directionCache.get(detail);
  const position = new THREE.IcosahedronGeometry(1, detail).getAttribute('position');
  const seen = new Set();
  const dirs = [];
  for (let i = 0; i < position.count; ++i) {
    const v = new THREE.Vector3().fromBufferAttribute(position, i).normalize();
    const key = `${v.x.toFixed(5)},${v.y.toFixed(5)},${v.z.toFixed(5)}`;
    if (seen.has(key)) continue;
    seen.add(key);
    dirs.push(v);
  }
  directionCache.set(detail, dirs);
  return dirs;
}

/**
 * BufferGeometry of the SSV with generating points `points` ([[x,y,z], ...], link frame) and
 * radius `radius` > 0, in the link frame.
 */
export function ssvGeometry(points, radius, detail = points.length <= 2 ? 5 : 3) {
  const dirs = sphereDirections(detail);
  const candidates = [];
  const normalOf = new Map();
  for (const p of points) {
    const centre = new THREE.Vector3(p[0], p[1], p[2]);
    for (const s of dirs) {
      const v = centre.clone().addScaledVector(s, radius);
      candidates.push(v);
      normalOf.set(v, s);
    }
  }
  const hull = new ConvexHull().setFromPoints(candidates);
  const positions = [];
  const normals = [];
  for (const face of hull.faces) {
    // Faces of three's quickhull are triangles: three half-edges around the face.
    let edge = face.edge;
    const corners = [];
    do {
      corners.push(edge.head().point);
      edge = edge.next;
    } while (edge !== face.edge);
    for (let k = 1; k + 1 < corners.length; ++k) {
      for (const c of [corners[0], corners[k], corners[k + 1]]) {
        positions.push(c.x, c.y, c.z);
        const n = normalOf.get(c);
        normals.push(n.x, n.y, n.z);
      }
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.setAttribute('normal', new THREE.Float32BufferAttribute(normals, 3));
  geometry.computeBoundingSphere();
  geometry.computeBoundingBox();
  return geometry;
}
