// The 3D view: the arm as a three.js scene graph built from the kinematic chain (each joint a
// fixed placement group holding a moving group), so that setting the joint angles is the
// forward kinematics. Visual meshes from the URDF where the report has them, otherwise links
// and joint discs drawn from the chain.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { inflate } from './data.js';

const BLANK_PNG = 'data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==';
const PATH_COLOR = 0x1f77b4;
const BLEND_COLOR = 0xe377c2;
const TARGET_COLOR = 0xd62728;

function setPose(obj, p) {
  obj.position.set(p[0], p[1], p[2]);
  obj.quaternion.set(p[3], p[4], p[5], p[6]);
}

// A cylinder from a to b (in the parent's frame).
function rod(a, b, radius, material) {
  const d = new THREE.Vector3().subVectors(b, a);
  const len = d.length();
  if (len < 1e-9) return null;
  const m = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, len, 20), material);
  m.position.copy(a).addScaledVector(d, 0.5);
  m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.clone().normalize());
  return m;
}

async function loadMesh(index, info) {
  const bytes = await inflate(document.getElementById(`soave-mesh-${index}`).textContent.trim());
  const manager = new THREE.LoadingManager();
  manager.setURLModifier(() => BLANK_PNG); // a mesh's texture would be a request: never
  if (info.format === 'stl') {
    const g = new STLLoader(manager).parse(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
    if (!g.attributes.normal) g.computeVertexNormals();
    return { geometry: g };
  }
  const text = new TextDecoder().decode(bytes);
  if (info.format === 'dae') {
    // URDF places a mesh by its visual origin; the file's up axis is not applied (as ROS tools
    // do), its unit is.
    const dae = new ColladaLoader(manager).parse(text.replace(/<up_axis>[^<]*<\/up_axis>/g, ''), '');
    return { object: dae.scene };
  }
  if (info.format === 'obj') return { object: new OBJLoader(manager).parse(text) };
  throw new Error(`mesh format ${info.format}`);
}

export class ArmView {
  constructor(container, meta) {
    this.meta = meta;
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(0xf4f6f8);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -3, 5);
    this.scene.add(sun);
    this.dirty = true;
    this.labels = [];
    this.buildArm();
  }

  buildArm() {
    const r = this.meta.robot;
    // the arm's size, for default link thickness and the camera
    let reach = 0;
    for (const j of r.joints) reach += Math.hypot(j.placement[0], j.placement[1], j.placement[2]);
    reach += Math.hypot(r.flange[0], r.flange[1], r.flange[2]) + Math.hypot(r.tool[0], r.tool[1], r.tool[2]);
    this.reach = reach = Math.max(reach, 0.2);
    const radius = Math.max(0.008, reach * 0.022);
    this.radius = radius;

    this.base = new THREE.Group();
    setPose(this.base, r.base);
    this.scene.add(this.base);
    const grid = new THREE.GridHelper(reach * 3, 12, 0x99a3ad, 0xd0d5da);
    grid.rotation.x = Math.PI / 2; // the world's floor is z = 0
    this.scene.add(grid);
    this.scene.add(new THREE.AxesHelper(reach * 0.25));

    this.moving = [];
    this.kinds = [];
    this.axes = [];
    let parent = this.base;
    const bodies = [this.base];
    for (const j of r.joints) {
      const place = new THREE.Group();
      setPose(place, j.placement);
      parent.add(place);
      const move = new THREE.Group();
      place.add(move);
      this.moving.push(move);
      this.kinds.push(j.kind);
      this.axes.push(new THREE.Vector3(j.axis[0], j.axis[1], j.axis[2]));
      bodies.push(move);
      parent = move;
    }
    this.flange = new THREE.Group();
    setPose(this.flange, r.flange);
    parent.add(this.flange);
    this.tool = new THREE.Group();
    setPose(this.tool, r.tool);
    this.flange.add(this.tool);
    this.bodies = bodies;

    // bodies with a visual of their own are drawn from it; the others from the chain
    const hasVisual = new Set(r.visuals.map((v) => v.body));
    const link = new THREE.MeshStandardMaterial({ color: 0xb8c2cc, metalness: 0.2, roughness: 0.55 });
    const disc = new THREE.MeshStandardMaterial({ color: 0xf28e2b, metalness: 0.1, roughness: 0.5 });
    const next = (b) => (b + 1 < r.joints.length ? r.joints[b + 1].placement : r.flange);
    for (let b = -1; b < r.joints.length; b++) {
      if (hasVisual.has(b)) continue;
      const body = bodies[b + 1];
      const p = next(b);
      const end = new THREE.Vector3(p[0], p[1], p[2]);
      // an L along the body's own joint axis, then across, as DH links look
      const ax = b >= 0 ? this.axes[b] : new THREE.Vector3(0, 0, 1);
      const corner = ax.clone().multiplyScalar(end.dot(ax));
      for (const piece of [rod(new THREE.Vector3(), corner, radius, link), rod(corner, end, radius, link)]) {
        if (piece) body.add(piece);
      }
      if (b >= 0) {
        const geom = this.kinds[b] === 'prismatic'
          ? new THREE.BoxGeometry(radius * 2.6, radius * 2.6, radius * 2.6)
          : new THREE.CylinderGeometry(radius * 1.7, radius * 1.7, radius * 2.4, 28);
        const d = new THREE.Mesh(geom, disc);
        d.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), ax);
        body.add(d);
      } else {
        const foot = new THREE.Mesh(new THREE.CylinderGeometry(radius * 3, radius * 3.4, radius, 32), link);
        foot.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1));
        body.add(foot);
      }
    }
    // the tool point
    const tcp = new THREE.Mesh(new THREE.SphereGeometry(radius * 0.8, 16, 12), new THREE.MeshStandardMaterial({ color: 0x2ca02c }));
    this.tool.add(tcp);
    this.tool.add(new THREE.AxesHelper(radius * 5));
  }

  async loadVisuals() {
    const r = this.meta.robot;
    const meshes = await Promise.all(this.meta.meshes.map((m, i) => loadMesh(i, m)));
    for (const v of r.visuals) {
      const mat = new THREE.MeshStandardMaterial({
        color: v.color ? new THREE.Color(v.color[0], v.color[1], v.color[2]) : 0xb8c2cc,
        opacity: v.color ? v.color[3] : 1,
        transparent: v.color ? v.color[3] < 1 : false,
        metalness: 0.15, roughness: 0.6,
      });
      const g = v.geometry;
      let obj;
      if (g.type === 'box') obj = new THREE.Mesh(new THREE.BoxGeometry(...g.size), mat);
      else if (g.type === 'sphere') obj = new THREE.Mesh(new THREE.SphereGeometry(g.radius, 24, 16), mat);
      else if (g.type === 'cylinder') {
        obj = new THREE.Mesh(new THREE.CylinderGeometry(g.radius, g.radius, g.length, 24), mat);
        obj.rotation.x = Math.PI / 2; // URDF cylinders run along z
        const holder = new THREE.Group();
        holder.add(obj);
        obj = holder;
      } else {
        const m = meshes[g.mesh];
        if (m.geometry) obj = new THREE.Mesh(m.geometry, mat);
        else {
          obj = m.object.clone(true);
          if (v.color || this.meta.meshes[g.mesh].format === 'obj') obj.traverse((o) => { if (o.isMesh) o.material = mat; });
        }
        const holder = new THREE.Group();
        holder.add(obj);
        holder.scale.set(...g.scale);
        obj = holder;
      }
      obj.traverse((o) => { if (o.isMesh) o.userData.visual = true; });
      const place = new THREE.Group();
      setPose(place, v.origin);
      place.add(obj);
      this.bodies[v.body + 1].add(place);
    }
    this.dirty = true;
  }

  // The TCP path (decimated for drawing), blends in another colour, labelled targets.
  addPath(data) {
    const { tcp, time, n } = data;
    const stride = Math.max(1, Math.ceil(n / 20000));
    const pts = [];
    for (let i = 0; i < n; i += stride) pts.push(tcp[0][i], tcp[1][i], tcp[2][i]);
    pts.push(tcp[0][n - 1], tcp[1][n - 1], tcp[2][n - 1]);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    this.scene.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: PATH_COLOR })));
    // frame the path and the arm's base
    g.computeBoundingBox();
    const box = g.boundingBox.clone().expandByPoint(this.base.position);
    const centre = box.getCenter(new THREE.Vector3());
    const size = Math.max(box.getSize(new THREE.Vector3()).length() / 2, this.reach * 0.5);
    this.controls.target.copy(centre);
    this.camera.position.copy(centre).add(new THREE.Vector3(1.0, -1.25, 0.8).normalize().multiplyScalar(size * 3.0));
    this.camera.near = size / 100;
    this.camera.far = size * 100;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    const bl = [];
    for (const b of this.meta.blends) {
      const lo = lowerIndex(time, b.start), hi = Math.min(lowerIndex(time, b.end), n - 1);
      const s = Math.max(1, Math.min(stride, Math.floor((hi - lo) / 64)));
      let prev = null;
      for (let i = lo; i <= hi; i += s) {
        const p = [tcp[0][i], tcp[1][i], tcp[2][i]];
        if (prev) bl.push(...prev, ...p);
        prev = p;
      }
    }
    if (bl.length) {
      const bg = new THREE.BufferGeometry();
      bg.setAttribute('position', new THREE.Float32BufferAttribute(bl, 3));
      const line = new THREE.LineSegments(bg, new THREE.LineBasicMaterial({ color: BLEND_COLOR, depthTest: false }));
      line.renderOrder = 2;
      this.scene.add(line);
    }
    const dot = new THREE.SphereGeometry(this.radius * 0.7, 14, 10);
    const solid = new THREE.MeshBasicMaterial({ color: TARGET_COLOR });
    const fly = new THREE.MeshBasicMaterial({ color: BLEND_COLOR, wireframe: true });
    const shown = this.meta.targets.slice(0, 500);
    for (const t of shown) {
      const m = new THREE.Mesh(dot, t.fly ? fly : solid);
      m.position.set(...t.position);
      this.scene.add(m);
      const el = document.createElement('div');
      el.className = 'target-label' + (t.fly ? ' fly' : '');
      el.textContent = t.label;
      this.container.appendChild(el);
      this.labels.push({ el, pos: new THREE.Vector3(...t.position) });
    }
  }

  setupCamera() {
    const reach = this.reach;
    this.camera = new THREE.PerspectiveCamera(45, 1, reach / 200, reach * 100);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(reach * 0.95, -reach * 1.15, reach * 0.8);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0, reach * 0.3);
    this.controls.update();
    this.controls.addEventListener('change', () => { this.dirty = true; });
    new ResizeObserver(() => this.resize()).observe(this.container);
    this.resize();
  }

  resize() {
    const w = Math.max(50, this.container.clientWidth), h = Math.max(50, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = w + 'px';
    this.renderer.domElement.style.height = h + 'px';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  setJoints(q) {
    for (let i = 0; i < this.moving.length; i++) {
      const g = this.moving[i];
      if (this.kinds[i] === 'prismatic') g.position.copy(this.axes[i]).multiplyScalar(q[i]);
      else g.quaternion.setFromAxisAngle(this.axes[i], q[i]);
    }
    this.dirty = true;
  }

  // Where a world point appears on the canvas [CSS px from its top left].
  screen(p) {
    const v = new THREE.Vector3(p[0], p[1], p[2]).project(this.camera);
    return [((v.x + 1) / 2) * this.container.clientWidth, ((1 - v.y) / 2) * this.container.clientHeight];
  }

  // What the scene holds: visuals from the URDF, their meshes and triangles.
  info() {
    let triangles = 0, meshes = 0;
    this.base.traverse((o) => {
      if (o.isMesh && o.userData.visual) {
        meshes++;
        const g = o.geometry;
        triangles += (g.index ? g.index.count : g.attributes.position.count) / 3;
      }
    });
    return { visuals: this.meta.robot.visuals.length, visualMeshes: meshes, visualTriangles: triangles, bodies: this.bodies.length };
  }

  // The tool point in the world, from the page's own forward kinematics.
  tcp() {
    this.scene.updateMatrixWorld(true);
    const p = new THREE.Vector3().setFromMatrixPosition(this.tool.matrixWorld);
    return [p.x, p.y, p.z];
  }

  render() {
    if (!this.dirty) return;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
    const w = this.container.clientWidth, h = this.container.clientHeight;
    const v = new THREE.Vector3();
    for (const l of this.labels) {
      v.copy(l.pos).project(this.camera);
      const hide = v.z > 1 || v.z < -1;
      l.el.style.display = hide ? 'none' : '';
      l.el.style.transform = `translate(${((v.x + 1) / 2) * w}px, ${((1 - v.y) / 2) * h}px)`;
    }
  }
}

function lowerIndex(time, t) {
  let lo = 0, hi = time.length;
  while (lo < hi) {
    const m = (lo + hi) >> 1;
    if (time[m] < t) lo = m + 1; else hi = m;
  }
  return lo;
}
