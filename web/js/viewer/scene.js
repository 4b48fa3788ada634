// The 3-D viewer: renderer, camera, lights, orbit controls and two groups (the map's voxels,
// and the overlays). Renders on demand (after a control change, resize or content change),
// not in a loop, so an idle page costs no CPU on a shared machine.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { disposeTree } from './overlays.js';

export function createViewer(container) {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setClearColor(0x20242a);
  renderer.localClippingEnabled = true; // the voxels' height cut-away
  container.append(renderer.domElement);

  const scene = new THREE.Scene();
  // z is up, as in the maps (x 20 m, y 10 m, z 5 m).
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 500);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.AmbientLight(0xffffff, 0.9));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(0.4, -0.6, 1);
  scene.add(sun);

  const voxels = new THREE.Group();
  const overlays = new THREE.Group();
  scene.add(voxels, overlays);

  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;

  const resolution = new THREE.Vector2(1, 1); // LineMaterial needs the canvas size in pixels
  let frame = 0;
  const render = () => {
    if (frame) return;
    frame = requestAnimationFrame(() => {
      frame = 0;
      renderer.render(scene, camera);
    });
  };
  const renderNow = () => renderer.render(scene, camera);
  controls.addEventListener('change', render);

  const resize = () => {
    const w = Math.max(1, container.clientWidth);
    const hgt = Math.max(1, container.clientHeight);
    renderer.setSize(w, hgt, false);
    renderer.domElement.style.width = '100%';
    renderer.domElement.style.height = '100%';
    camera.aspect = w / hgt;
    camera.updateProjectionMatrix();
    renderer.getDrawingBufferSize(resolution);
    overlays.traverse((o) => o.material?.resolution?.copy(resolution));
    render();
  };
  const observer = new ResizeObserver(resize);
  observer.observe(container);
  resize();

  // Look at a box [min, max] from the south-west, above.
  function frameBox(min, max) {
    const centre = new THREE.Vector3().addVectors(min, max).multiplyScalar(0.5);
    const size = new THREE.Vector3().subVectors(max, min).length();
    camera.position.set(centre.x - 0.35 * size, centre.y - 0.75 * size, centre.z + 0.6 * size);
    camera.near = size / 500;
    camera.far = size * 10;
    camera.updateProjectionMatrix();
    controls.target.copy(centre);
    controls.update();
    render();
  }

  function setGroup(group, objects) {
    for (const child of [...group.children]) {
      group.remove(child);
      disposeTree(child);
    }
    for (const o of objects) if (o) group.add(o);
    render();
  }

  return {
    renderer,
    camera,
    controls,
    resolution,
    render,
    renderNow,
    frameBox,
    setVoxels: (objects) => setGroup(voxels, objects),
    setOverlays: (objects) => setGroup(overlays, objects),
    canvas: renderer.domElement,
    dispose() {
      observer.disconnect();
      controls.dispose();
      setGroup(voxels, []);
      setGroup(overlays, []);
      renderer.dispose();
      renderer.domElement.remove();
    },
  };
}
