// The 3D view of a packing (three.js, vendored): spheres and spherocylinders at their
// final size, as instanced meshes (one per particle shape), in their periodic box;
// coloured by species or by orientation; OrbitControls to rotate, zoom and pan. It
// renders on demand (after each change), not in a loop.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const BACKGROUND = 0x1b2030;
const PALETTE = ['#5b9bd5', '#f28e2b', '#76b947', '#e15759', '#b07aa1', '#edc948'];

function speciesColour(k) {
  return new THREE.Color(PALETTE[k % PALETTE.length]);
}

// |u_x|, |u_y|, |u_z| as red, green, blue: rods along one axis share a colour.
function orientationColour(u) {
  return new THREE.Color().setRGB(Math.abs(u[0]), Math.abs(u[1]), Math.abs(u[2]), THREE.SRGBColorSpace);
}

export function createViewer(canvas, packing, legend) {
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    throw new Error(`WebGL is not available in this browser (${e.message})`);
  }
  // the drawing buffer follows the canvas's size on the page
  const width = canvas.clientWidth || canvas.width;
  const height = canvas.clientHeight || canvas.height;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(width, height, false);

  const L = packing.box;
  const particles = packing.particles;
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  const camera = new THREE.PerspectiveCamera(35, width / height, L / 100, L * 50);
  // far enough that the box fits the narrower of the two directions of the view
  const homeAt = (aspect) => new THREE.Vector3(1.0, 0.72, 1.25).normalize().multiplyScalar((2.9 * L) / Math.min(1, aspect));
  let home = homeAt(width / height);
  camera.position.copy(home);
  scene.add(camera);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.position.set(0.4, 1.0, 0.6);
  camera.add(sun); // the light turns with the view, so the front is always lit

  const world = new THREE.Group();
  world.position.set(-L / 2, -L / 2, -L / 2);
  scene.add(world);
  const edges = new THREE.LineSegments(
    new THREE.EdgesGeometry(new THREE.BoxGeometry(L, L, L)),
    new THREE.LineBasicMaterial({ color: 0x9aa3b5 }),
  );
  edges.position.set(L / 2, L / 2, L / 2);
  world.add(edges);

  // one instanced mesh per shape: spheres share one unit sphere and rods one unit capsule
  // per aspect ratio l/d, each scaled per instance by its own diameter (so a size
  // distribution is one mesh, not one per size); ellipsoids share one unit sphere, scaled
  // per instance by their semi-axes and turned by their orientation
  const shapes = new Map();
  particles.forEach((p, i) => {
    const g = p.length / p.diameter;
    const key = p.semi_axes ? 'ellipsoid' : `${g.toPrecision(12)}`;
    if (!shapes.has(key)) shapes.set(key, { g, e: !!p.semi_axes, members: [] });
    shapes.get(key).members.push(i);
  });
  const material = new THREE.MeshStandardMaterial({ roughness: 0.55, metalness: 0.05 });
  const meshes = [];
  const up = new THREE.Vector3(0, 1, 0);
  const m = new THREE.Matrix4();
  const q = new THREE.Quaternion();
  const one = new THREE.Vector3(1, 1, 1);
  for (const s of shapes.values()) {
    const geometry = s.e
      ? new THREE.SphereGeometry(1, 20, 14)
      : s.g > 0
        ? new THREE.CapsuleGeometry(0.5, s.g, 6, 16)
        : new THREE.SphereGeometry(0.5, 20, 14);
    const mesh = new THREE.InstancedMesh(geometry, material, s.members.length);
    s.members.forEach((i, k) => {
      const p = particles[i];
      if (s.e) {
        // the file's quaternion is [w, x, y, z], body frame to box frame
        const [w, x, y, z] = p.orientation;
        q.set(x, y, z, w);
        m.compose(new THREE.Vector3(...p.center), q, new THREE.Vector3(...p.semi_axes));
      } else {
        q.setFromUnitVectors(up, new THREE.Vector3(...p.axis).normalize());
        m.compose(new THREE.Vector3(...p.center), q, one.clone().multiplyScalar(p.diameter));
      }
      mesh.setMatrixAt(k, m);
    });
    mesh.instanceMatrix.needsUpdate = true;
    world.add(mesh);
    meshes.push({ mesh, members: s.members });
  }
  // the kinds of shape drawn, for tests and tools: "ellipsoid", "rod", "sphere"
  canvas.dataset.shapes = [...new Set([...shapes.values()].map((s) => (s.e ? 'ellipsoid' : s.g > 0 ? 'rod' : 'sphere')))]
    .sort()
    .join(',');

  const controls = new OrbitControls(camera, canvas);
  controls.target.set(0, 0, 0);
  controls.minDistance = L * 0.2;
  controls.maxDistance = L * 20;

  let frames = 0;
  function render() {
    renderer.render(scene, camera);
    frames += 1;
    canvas.dataset.frames = String(frames);
  }
  controls.addEventListener('change', render);
  // until the view is turned, a resize keeps the whole box in view
  let moved = false;
  controls.addEventListener('start', () => {
    moved = true;
  });
  new ResizeObserver(() => {
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    if (w > 0 && h > 0) {
      renderer.setSize(w, h, false);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      if (!moved) {
        home = homeAt(w / h);
        camera.position.copy(home);
        controls.update();
      }
      render();
    }
  }).observe(canvas);

  const species = [...new Set(particles.map((p) => p.species))].sort((a, b) => a - b);
  const rods = particles.some((p) => p.length > 0 || p.semi_axes);

  function setColour(mode) {
    const byOrientation = mode === 'orientation' && rods;
    for (const { mesh, members } of meshes) {
      members.forEach((i, k) => {
        const p = particles[i];
        const oriented = p.length > 0 || (p.semi_axes && p.semi_axes[0] < p.semi_axes[2]);
        mesh.setColorAt(k, byOrientation && oriented ? orientationColour(p.axis) : speciesColour(p.species));
      });
      mesh.instanceColor.needsUpdate = true;
    }
    canvas.dataset.colour = byOrientation ? 'orientation' : 'species';
    if (legend) {
      if (byOrientation) {
        legend.replaceChildren('Colour: |u_x| red, |u_y| green, |u_z| blue.');
      } else {
        legend.replaceChildren(
          ...species.flatMap((k) => {
            const p = particles.find((x) => x.species === k);
            const n = particles.filter((x) => x.species === k).length;
            const swatch = document.createElement('span');
            swatch.className = 'swatch';
            swatch.style.background = PALETTE[k % PALETTE.length];
            const shape = p.semi_axes
              ? `ellipsoids, semi-axes ${p.semi_axes.map((a) => a.toFixed(4)).join(' : ')}`
              : p.length > 0
                ? `spherocylinders, d = ${p.diameter.toFixed(4)}, l = ${p.length.toFixed(4)}`
                : `spheres, d = ${p.diameter.toFixed(4)}`;
            return [swatch, ` species ${k}: ${n} ${shape}   `];
          }),
          mode === 'orientation' && !rods ? '(spheres have no orientation)' : '',
        );
      }
    }
    render();
  }

  function reset() {
    camera.position.copy(home);
    controls.target.set(0, 0, 0);
    controls.update();
    render();
  }

  setColour('species');
  controls.update();
  render();
  canvas.dataset.drawn = String(particles.length);
  return { setColour, reset, render };
}
