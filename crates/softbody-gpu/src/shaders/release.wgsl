// The release mode on the GPU: the thesis's settle, goals fixed, every particle on its own.
//
// Per step, three dispatches over one bind group:
//   `step`   (a thread per particle): v ← (v + (g − x) · pull + accel_h) · keep, x ← x + h v, per
//            axis, exactly the CPU's arithmetic (`softbody::dynamics::integrate`); a particle
//            farther than the tolerance from its goal, or faster, sets its body's `moving` flag.
//   `settle` (a thread per body): counts the step; a moving body whose flag stayed clear comes to
//            rest at this step (`Activation::settled`); the flag is cleared for the next step.
//   `zero`   (a thread per particle): a body that came to rest in this step stops (v ← 0), as the
//            CPU's body does.
// The flags are set with `atomicOr`, whose result does not depend on the order of the threads:
// the same device gives the same bits run to run.

struct Globals {
    particles: u32,
    dims: u32,
    bodies: u32,
    // Threads per row of the dispatch grid (a dispatch is at most 65535 workgroups wide).
    row: u32,
}

struct Body {
    keep: f32,
    pull: f32,
    h: f32,
    tol_position2: f32,
    tol_velocity2: f32,
    pad0: f32,
    pad1: f32,
    pad2: f32,
    accel_h: vec4<f32>,
}

// state: 0 deforming (not stepped), 1 moving, 2 at rest.
struct Status {
    state: u32,
    just_rested: u32,
    steps: u32,
    rest_step: u32,
}

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var<storage, read_write> x: array<f32>;
@group(0) @binding(2) var<storage, read_write> v: array<f32>;
@group(0) @binding(3) var<storage, read> goals: array<f32>;
@group(0) @binding(4) var<storage, read> owner: array<u32>;
@group(0) @binding(5) var<storage, read> bodies: array<Body>;
@group(0) @binding(6) var<storage, read_write> status: array<Status>;
@group(0) @binding(7) var<storage, read_write> moving: array<atomic<u32>>;

const MOVING: u32 = 1u;
const AT_REST: u32 = 2u;

@compute @workgroup_size(256)
fn step(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x + id.y * globals.row;
    if (i >= globals.particles) {
        return;
    }
    let b = owner[i];
    if (status[b].state != MOVING) {
        return;
    }
    let p = bodies[b];
    var d2 = 0.0;
    var s2 = 0.0;
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        let j = i * globals.dims + k;
        let g = goals[j];
        let nv = (v[j] + (g - x[j]) * p.pull + p.accel_h[k]) * p.keep;
        let nx = x[j] + nv * p.h;
        v[j] = nv;
        x[j] = nx;
        let left = g - nx;
        d2 = d2 + left * left;
        s2 = s2 + nv * nv;
    }
    if (d2 > p.tol_position2 || s2 > p.tol_velocity2) {
        atomicOr(&moving[b], 1u);
    }
}

@compute @workgroup_size(64)
fn settle(@builtin(global_invocation_id) id: vec3<u32>) {
    let b = id.x;
    if (b >= globals.bodies) {
        return;
    }
    var s = status[b];
    s.steps = s.steps + 1u;
    s.just_rested = 0u;
    if (s.state == MOVING && atomicLoad(&moving[b]) == 0u) {
        s.state = AT_REST;
        s.rest_step = s.steps;
        s.just_rested = 1u;
    }
    status[b] = s;
    atomicStore(&moving[b], 0u);
}

@compute @workgroup_size(256)
fn zero(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x + id.y * globals.row;
    if (i >= globals.particles) {
        return;
    }
    if (status[owner[i]].just_rested == 1u) {
        for (var k = 0u; k < globals.dims; k = k + 1u) {
            v[i * globals.dims + k] = 0.0;
        }
    }
}
