// Renderer, camera and orbit controls. The world frame of the session is z-up (metres), so the
// camera's up is +z and the grid lies in the x-y plane; the axes at the origin show the frame.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { setLineResolution } from "./lines.js";

export class View {
  constructor(container) {
    this.container = container;
    // preserveDrawingBuffer: the screenshot button and the tests read the canvas after a frame.
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0x1d2127);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.005, 200);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(1.5, -1.5, 1.2);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -3, 5);
    this.scene.add(sun);
    this.axes = new THREE.AxesHelper(0.15);
    this.scene.add(this.axes);
    this.grid = null;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    setLineResolution(w, h);
  }

  // Grid of 0.1 m squares (1 m when the scene is large) under the content, camera framing it.
  frame(root) {
    const box = new THREE.Box3().setFromObject(root);
    if (box.isEmpty()) box.set(new THREE.Vector3(-0.5, -0.5, 0), new THREE.Vector3(0.5, 0.5, 0.5));
    const centre = box.getCenter(new THREE.Vector3());
    const size = Math.max(0.2, box.getSize(new THREE.Vector3()).length());
    const cell = size > 6 ? 1 : 0.1;
    const extent = Math.ceil((size * 1.5) / cell) * cell;
    if (this.grid) this.scene.remove(this.grid);
    this.grid = new THREE.GridHelper(extent, Math.round(extent / cell), 0x59606b, 0x3a4049);
    this.grid.rotation.x = Math.PI / 2;
    this.grid.position.set(
      Math.round(centre.x / cell) * cell,
      Math.round(centre.y / cell) * cell,
      Math.min(0, box.min.z),
    );
    this.scene.add(this.grid);
    this.gridCell = cell;
    this.controls.target.copy(centre);
    this.camera.position
      .copy(centre)
      .add(new THREE.Vector3(0.45, -0.62, 0.42).multiplyScalar(size));
    this.camera.near = size / 500;
    this.camera.far = size * 50;
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }

  // Head-coupled perspective ("fish tank" VR, thesis 1.2): the eye at the tracked head position,
  // looking at the workspace centre the orbit controls keep.
  headCamera(pose) {
    this.camera.position.set(pose[0], pose[1], pose[2]);
    this.camera.lookAt(this.controls.target);
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}
