// A world's bodies on the GPU, one step at a time: the release mode (the thesis's settle, goals
// fixed) and the continuous mode (the pose fitted every step: rigid, linear or quadratic goals).
//
// Layout: every body's particles start at a multiple of 256, so that each workgroup of a particle
// dispatch belongs to one body; the padding after a body's particles has owner NONE. Positions,
// velocities, goals and rest offsets are flat f32 arrays, `dims` to a particle.
//
// Per step:
//   `release_step`    (a thread per particle of a release-mode body): v ← (v + (g − x) · pull +
//                     accel_h) · keep, x ← x + h v, per axis, the CPU's arithmetic
//                     (`softbody::dynamics::integrate`).
//   `continuous_step` (a thread per particle of a continuous body): goals g = T q + c from the
//                     step's constants, then the update in relative coordinates (d = T q − (x − c)),
//                     damping towards the rigid motion (`lin + Ω (x − c)`), as the CPU's lane kernel
//                     (`softbody::kernels::goals_step`) does; and the next fit's moment sums of the
//                     new positions, as offsets from their goals (`Σ e`, `Σ e qᵀ` with
//                     e = (x − c) − T q, from which `Σ (x − c)` and `Σ (x − c) qᵀ` follow
//                     exactly), reduced over the workgroup in a fixed tree into one partial per
//                     workgroup.
//   `quadratic_step`  (a thread per particle of a continuous body with quadratic goals): as
//                     `continuous_step` with goals g = T̃ q̃ + c over the centred quadratic basis
//                     q̃ (taken from q on the fly, as the CPU's lane kernel does), and the sums
//                     `Σ e`, `Σ e q̃ᵀ` over all its terms (30 floats, reduced in three rounds).
//   `bodies_step`     (a workgroup per body): adds the body's partials in a fixed order
//                     (compensated), counts the step and applies the rest test; for a continuous body
//                     fits the next pose from the sums (centre, rotation: closed form in 2D, Horn's
//                     quaternion in 3D; linear: the volume-preserving fit blended by β; quadratic:
//                     T̃ = β Apq̃ Aq̃q̃⁻¹ + (1 − β) [R 0], Müller et al. 2005) and writes the
//                     next step's constants (the rigid motion carried on, as the CPU's ledger).
//   `zero`            (a thread per particle): a release-mode body that came to rest in this step
//                     stops (v ← 0), as the CPU's does.
// Any particle outside a tolerance sets its body's `moving` flag with `atomicOr`. Nothing depends
// on the order threads run in: one device gives the same bits run to run.
//
// WGSL has no f64. The centre of mass is kept as a pair of f32 (hi + lo, exact sums), so that the
// goals' centre does not creep by rounding: the pull adds `lo − T q̄` to every velocity, as the
// CPU's goal bias does.

struct Globals {
    particles: u32,
    dims: u32,
    bodies: u32,
    // Threads per row of the particle dispatch grid (a dispatch is at most 65535 workgroups wide).
    row: u32,
}

// One body's constants, uploaded once.
struct Body {
    keep: f32,
    pull: f32,
    h: f32,
    tol_position2: f32,
    tol_velocity2: f32,
    mode: u32,
    deformation: u32,
    beta: f32,
    damping: f32,
    drag: f32,
    count: u32,
    group_first: u32,
    group_count: u32,
    first: u32,
    // The quadratic basis' length (5 in 2D, 9 in 3D) for quadratic goals, else 0.
    terms: u32,
    // Whether the body takes the physical step (`physical.wgsl`): a continuous body in a world
    // with gravity, walls or obstacles.
    physical: u32,
    // Release mode: h a plus the goal bias correction.
    accel_h: vec4<f32>,
    // Continuous mode: the acceleration.
    accel: vec4<f32>,
    sum_mq: vec4<f32>,
    mean_q: vec4<f32>,
    aqq: mat3x3<f32>,
    aqq_inv: mat3x3<f32>,
}

// state: 0 deforming (not stepped), 1 moving, 2 at rest.
struct Status {
    state: u32,
    just_rested: u32,
    steps: u32,
    rest_step: u32,
}

// A continuous body's constants for its next step, written by `bodies_step`.
struct Step {
    t: mat3x3<f32>,
    spin: mat3x3<f32>,
    centre: vec4<f32>,
    accel_h: vec4<f32>,
    lin: vec4<f32>,
    keep: f32,
    rigid: u32,
    pad0: u32,
    pad1: u32,
    // Quadratic goals: T̃'s columns past the linear ones (the squares, then the cross terms).
    quad: array<vec4<f32>, 6>,
}

// Whether every body was at rest after a step: `unrested[k % 2]` counts the bodies not at rest
// after step k (counted in step k's `bodies_step`, read and cleared by body 0's in step k + 1);
// `first` is the first step after which none was (0: none yet).
struct Resting {
    unrested: array<atomic<u32>, 2>,
    first: u32,
    pad: u32,
}

// A continuous body's pose and rigid motion, carried from step to step.
struct Motion {
    t: mat3x3<f32>,
    centre_hi: vec4<f32>,
    centre_lo: vec4<f32>,
    velocity: vec4<f32>,
    // The angular momentum as a vector: (L₁₂, L₂₀, L₀₁) of the skew matrix; 2D has only z.
    momentum: vec4<f32>,
    // 2D: (cos θ, sin θ); 3D: the quaternion (x, y, z, w).
    rotation: vec4<f32>,
    // Quadratic goals: T̃'s columns past the linear ones, as in `Step`.
    quad: array<vec4<f32>, 6>,
}

// A quadratic body's rest moments over the centred basis q̃ (`softbody::QuadraticRest`):
// 9 × 9 row-major whatever the basis' length. `proj` is Aq̃q̃ Aq̃q̃⁺ (the identity where Aq̃q̃ has
// full rank), taken in f64 on the CPU.
struct Quad {
    inv: array<f32, 81>,
    aqq: array<f32, 81>,
    proj: array<f32, 81>,
    mean: array<f32, 12>,
    sum: array<f32, 12>,
}

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var<storage, read_write> x: array<f32>;
@group(0) @binding(2) var<storage, read_write> v: array<f32>;
@group(0) @binding(3) var<storage, read_write> goals: array<f32>;
@group(0) @binding(4) var<storage, read> owner: array<u32>;
@group(0) @binding(5) var<storage, read> bodies: array<Body>;
@group(0) @binding(6) var<storage, read_write> status: array<Status>;
@group(0) @binding(7) var<storage, read_write> moving: array<atomic<u32>>;
@group(0) @binding(8) var<storage, read> offsets: array<f32>;
@group(0) @binding(9) var<storage, read_write> steps: array<Step>;
@group(0) @binding(10) var<storage, read_write> partials: array<f32>;
@group(0) @binding(11) var<storage, read_write> motion: array<Motion>;
@group(0) @binding(12) var<storage, read_write> resting: Resting;
@group(0) @binding(13) var<storage, read> quads: array<Quad>;

const NONE: u32 = 0xffffffffu;
const MOVING: u32 = 1u;
const AT_REST: u32 = 2u;
const RELEASE: u32 = 0u;
const CONTINUOUS: u32 = 1u;
// A physical world's step that does nothing (`Plan::halt`).
const HALTED: u32 = 0xfffffffeu;
const LINEAR: u32 = 1u;
// Floats in one partial: Σ d (3), Σ d qᵀ (3 × 3, row-major).
const SUMS: u32 = 12u;
// Quadratic goals' partial: Σ e (3), Σ e q̃ᵀ (3 × 9, row-major).
const QSUMS: u32 = 30u;
// The stride of the partials: room for either.
const PARTIAL: u32 = 32u;

var<workgroup> group_body: u32;
var<workgroup> sums: array<array<f32, 12>, 256>;
var<workgroup> total: array<f32, 30>;

// A particle's position, velocity and rest offset as vectors (z = 0 in 2D).
fn x_of(i: u32) -> vec3<f32> {
    var out = vec3<f32>(0.0);
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        out[k] = x[i * globals.dims + k];
    }
    return out;
}

fn v_of(i: u32) -> vec3<f32> {
    var out = vec3<f32>(0.0);
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        out[k] = v[i * globals.dims + k];
    }
    return out;
}

fn q_of(i: u32) -> vec3<f32> {
    var out = vec3<f32>(0.0);
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        out[k] = offsets[i * globals.dims + k];
    }
    return out;
}

// Writes a particle's new position, velocity and goal.
fn put(i: u32, nx: vec3<f32>, nv: vec3<f32>, g: vec3<f32>) {
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        let j = i * globals.dims + k;
        x[j] = nx[k];
        v[j] = nv[k];
        goals[j] = g[k];
    }
}

@compute @workgroup_size(256)
fn release_step(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x + id.y * globals.row;
    if (i >= globals.particles) {
        return;
    }
    let b = owner[i];
    if (b == NONE || status[b].state != MOVING || bodies[b].mode != RELEASE || plan.halt == 1u) {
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

// The tree sum of `sums` over the workgroup into `sums[0]`.
fn reduce_sums(li: u32) {
    workgroupBarrier();
    for (var s = 128u; s > 0u; s = s >> 1u) {
        if (li < s) {
            for (var k = 0u; k < SUMS; k = k + 1u) {
                sums[li][k] = sums[li][k] + sums[li + s][k];
            }
        }
        workgroupBarrier();
    }
}

// The continuous body whose particles workgroup `i / 256` holds, with quadratic goals or
// without them as `quadratic` asks; NONE for any other (thread 0 looks it up, all get it).
fn continuous_group(li: u32, i: u32, quadratic: bool) -> u32 {
    if (li == 0u) {
        var b = NONE;
        if (i < globals.particles) {
            b = owner[i];
        }
        if (b != NONE && (bodies[b].mode != CONTINUOUS || (bodies[b].terms != 0u) != quadratic
            || bodies[b].physical == 1u)) {
            b = NONE;
        }
        group_body = b;
    }
    return workgroupUniformLoad(&group_body);
}

// Particle `i` of continuous body `b` pulled towards its goal `tq + c` (`tq` = T q or T̃ q̃, the
// goal relative to the step's centre c): d = tq − (x − c), the velocity update damped towards the
// rigid motion, the position update; writes x, v and the goal, and flags the body when the
// particle is outside a tolerance. Returns the new position.
fn update(i: u32, b: u32, tq: vec3<f32>) -> vec3<f32> {
    let p = bodies[b];
    let st = steps[b];
    let xv = x_of(i);
    let vv = v_of(i);
    let c = st.centre.xyz;
    let rel = xv - c;
    let d = tq - rel;
    var nv = (vv + d * p.pull + st.accel_h.xyz) * st.keep;
    if (st.rigid == 1u) {
        nv = nv + (st.lin.xyz + st.spin * rel);
    }
    let step = nv * p.h;
    let left = d - step;
    let nx = xv + step;
    put(i, nx, nv, tq + c);
    if (dot(left, left) > p.tol_position2 || dot(nv, nv) > p.tol_velocity2) {
        atomicOr(&moving[b], 1u);
    }
    return nx;
}

@compute @workgroup_size(256)
fn continuous_step(
    @builtin(global_invocation_id) id: vec3<u32>,
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let group = wid.x + wid.y * (globals.row / 256u);
    let i = group * 256u + li;
    let b = continuous_group(li, i, false);
    if (b == NONE) {
        return;
    }
    var acc: array<f32, 12>;
    if (i < globals.particles && owner[i] == b) {
        let q = q_of(i);
        let tq = steps[b].t * q;
        let nx = update(i, b, tq);
        // The sums are of e = (x − c) − T q, the particle's offset from its goal: small where
        // x − c is large and nearly cancels over the body, so that f32 keeps them well.
        let e = (nx - steps[b].centre.xyz) - tq;
        for (var r = 0u; r < 3u; r = r + 1u) {
            acc[r] = e[r];
            for (var k = 0u; k < 3u; k = k + 1u) {
                acc[3u + 3u * r + k] = e[r] * q[k];
            }
        }
    }
    sums[li] = acc;
    reduce_sums(li);
    if (li == 0u) {
        for (var k = 0u; k < SUMS; k = k + 1u) {
            partials[group * PARTIAL + k] = sums[0][k];
        }
    }
}

// The centred quadratic basis of rest offset `q` for body `b`: q, the squares, the cross terms
// (2D: x y; 3D: x y, y z, z x), each quadratic term less its mean (`RestShape::quad_basis`).
fn basis_of(q: vec3<f32>, b: u32) -> array<f32, 9> {
    var out: array<f32, 9>;
    if (globals.dims == 2u) {
        out = array<f32, 9>(q.x, q.y, q.x * q.x, q.y * q.y, q.x * q.y, 0.0, 0.0, 0.0, 0.0);
    } else {
        out = array<f32, 9>(q.x, q.y, q.z, q.x * q.x, q.y * q.y, q.z * q.z, q.x * q.y, q.y * q.z, q.z * q.x);
    }
    for (var k = 0u; k < 9u; k = k + 1u) {
        out[k] = out[k] - quads[b].mean[k];
    }
    return out;
}

// Reduces 30 sums per thread over the workgroup in three rounds of ten through `sums`; thread
// 0 finds them in `total`.
fn reduce_thirty(li: u32, acc: array<f32, 30>) {
    for (var round = 0u; round < 3u; round = round + 1u) {
        for (var k = 0u; k < 10u; k = k + 1u) {
            sums[li][k] = acc[round * 10u + k];
        }
        sums[li][10] = 0.0;
        sums[li][11] = 0.0;
        reduce_sums(li);
        if (li == 0u) {
            for (var k = 0u; k < 10u; k = k + 1u) {
                total[round * 10u + k] = sums[0][k];
            }
        }
    }
}

@compute @workgroup_size(256)
fn quadratic_step(
    @builtin(global_invocation_id) id: vec3<u32>,
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let group = wid.x + wid.y * (globals.row / 256u);
    let i = group * 256u + li;
    let b = continuous_group(li, i, true);
    if (b == NONE) {
        return;
    }
    var acc: array<f32, 30>;
    if (i < globals.particles && owner[i] == b) {
        let st = steps[b];
        let terms = bodies[b].terms;
        let q = q_of(i);
        let qb = basis_of(q, b);
        var tq = st.t * q;
        for (var k = globals.dims; k < terms; k = k + 1u) {
            tq = tq + st.quad[k - globals.dims].xyz * qb[k];
        }
        let nx = update(i, b, tq);
        let e = (nx - st.centre.xyz) - tq;
        for (var r = 0u; r < 3u; r = r + 1u) {
            acc[r] = e[r];
            for (var k = 0u; k < terms; k = k + 1u) {
                acc[3u + 9u * r + k] = e[r] * qb[k];
            }
        }
    }
    reduce_thirty(li, acc);
    if (li == 0u) {
        for (var k = 0u; k < QSUMS; k = k + 1u) {
            partials[group * PARTIAL + k] = total[k];
        }
    }
}

@compute @workgroup_size(256)
fn bodies_step(
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let b = wid.x;
    if (b >= globals.bodies) {
        return;
    }
    if (li == 0u) {
        group_body = select(bodies[b].mode, HALTED, plan.halt == 1u);
    }
    let mode = workgroupUniformLoad(&group_body);
    if (mode == HALTED) {
        return;
    }
    let terms = bodies[b].terms;
    if (mode == CONTINUOUS && bodies[b].physical == 1u) {
        // Fitted in every substep (`physical_fit`): only the rest rule is left.
        if (li == 0u) {
            settle(b, mode);
        }
        return;
    }
    if (mode == CONTINUOUS && terms != 0u) {
        // As below, over the 30 sums of quadratic goals.
        let p = bodies[b];
        var acc: array<f32, 30>;
        var lost: array<f32, 30>;
        for (var g = li; g < p.group_count; g = g + 256u) {
            let base = (p.group_first + g) * PARTIAL;
            for (var k = 0u; k < QSUMS; k = k + 1u) {
                let y = partials[base + k] - lost[k];
                let t = acc[k] + y;
                lost[k] = (t - acc[k]) - y;
                acc[k] = t;
            }
        }
        reduce_thirty(li, acc);
    } else if (mode == CONTINUOUS) {
        // Each thread adds every 256th partial, compensated (the partials are large and cancel:
        // offsets from the centre), then the threads' sums are added in a tree.
        let p = bodies[b];
        var acc: array<f32, 12>;
        var lost: array<f32, 12>;
        for (var g = li; g < p.group_count; g = g + 256u) {
            let base = (p.group_first + g) * PARTIAL;
            for (var k = 0u; k < SUMS; k = k + 1u) {
                let y = partials[base + k] - lost[k];
                let t = acc[k] + y;
                lost[k] = (t - acc[k]) - y;
                acc[k] = t;
            }
        }
        sums[li] = acc;
        reduce_sums(li);
    }
    if (li == 0u) {
        settle(b, mode);
        if (mode == CONTINUOUS && terms != 0u) {
            fit_quadratic(b);
            prepare(b);
        } else if (mode == CONTINUOUS) {
            fit(b, sums[0]);
            prepare(b);
        }
    }
}

// Counts the step and applies the rest rule (`Activation::settled`): a release-mode body that is
// moving comes to rest when no particle is outside a tolerance; a continuous body is at rest while
// none is.
fn settle(b: u32, mode: u32) {
    var s = status[b];
    if (b == 0u && s.steps > 0u) {
        // The count of the step before this one is complete (it was a dispatch of its own).
        let last = s.steps % 2u;
        if (atomicLoad(&resting.unrested[last]) == 0u && resting.first == 0u) {
            resting.first = s.steps;
        }
        atomicStore(&resting.unrested[last], 0u);
    }
    s.steps = s.steps + 1u;
    s.just_rested = 0u;
    let still = atomicLoad(&moving[b]) == 0u;
    if (mode == RELEASE) {
        if (s.state == MOVING && still) {
            s.state = AT_REST;
            s.rest_step = s.steps;
            s.just_rested = 1u;
        }
    } else if (bodies[b].physical == 1u) {
        // `Activation::physical`: at rest once calm for REST_HOLD_STEPS steps running.
        var q = phys[b];
        q.calm = select(0u, q.calm + 1u, still);
        phys[b] = q;
        if (q.calm < REST_HOLD_STEPS) {
            s.state = MOVING;
        } else if (s.state != AT_REST) {
            s.state = AT_REST;
            s.rest_step = s.steps;
        }
    } else if (!still) {
        s.state = MOVING;
    } else if (s.state != AT_REST) {
        s.state = AT_REST;
        s.rest_step = s.steps;
    }
    if (s.state != AT_REST) {
        atomicAdd(&resting.unrested[s.steps % 2u], 1u);
    }
    status[b] = s;
    atomicStore(&moving[b], 0u);
}

// Eigenvalues and eigenvectors (columns) of a symmetric 4 × 4 matrix by cyclic Jacobi rotations,
// as the CPU's `SmallMatrix::jacobi_eigen`.
struct Eigen {
    values: vec4<f32>,
    vectors: mat4x4<f32>,
}

fn jacobi(m: mat4x4<f32>) -> Eigen {
    var a = m;
    var e = mat4x4<f32>(
        vec4<f32>(1.0, 0.0, 0.0, 0.0),
        vec4<f32>(0.0, 1.0, 0.0, 0.0),
        vec4<f32>(0.0, 0.0, 1.0, 0.0),
        vec4<f32>(0.0, 0.0, 0.0, 1.0),
    );
    // In f32 the off-diagonal part stops shrinking near (ulp of the diagonal)²: the sweeps end
    // there, or when a sweep no longer shrinks it, rather than after all 32.
    var last_off = 3.4028234e38;
    for (var sweep = 0u; sweep < 32u; sweep = sweep + 1u) {
        var off = 0.0;
        var diag = 0.0;
        for (var r = 0u; r < 4u; r = r + 1u) {
            diag = diag + a[r][r] * a[r][r];
            for (var c = r + 1u; c < 4u; c = c + 1u) {
                off = off + a[c][r] * a[c][r];
            }
        }
        if (off <= 1e-14 * max(diag, 1e-30) || off >= last_off) {
            break;
        }
        last_off = off;
        for (var p = 0u; p < 4u; p = p + 1u) {
            for (var q = p + 1u; q < 4u; q = q + 1u) {
                let apq = a[q][p];
                if (apq == 0.0) {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                var t = sign(theta) / (abs(theta) + sqrt(theta * theta + 1.0));
                if (theta == 0.0) {
                    t = 1.0;
                }
                let c = 1.0 / sqrt(t * t + 1.0);
                let s = t * c;
                // Columns p and q (a[col][row]).
                for (var k = 0u; k < 4u; k = k + 1u) {
                    let akp = a[p][k];
                    let akq = a[q][k];
                    a[p][k] = c * akp - s * akq;
                    a[q][k] = s * akp + c * akq;
                }
                // Rows p and q.
                for (var k = 0u; k < 4u; k = k + 1u) {
                    let apk = a[k][p];
                    let aqk = a[k][q];
                    a[k][p] = c * apk - s * aqk;
                    a[k][q] = s * apk + c * aqk;
                }
                for (var k = 0u; k < 4u; k = k + 1u) {
                    let vkp = e[p][k];
                    let vkq = e[q][k];
                    e[p][k] = c * vkp - s * vkq;
                    e[q][k] = s * vkp + c * vkq;
                }
            }
        }
    }
    return Eigen(vec4<f32>(a[0][0], a[1][1], a[2][2], a[3][3]), e);
}

fn max_abs(m: mat3x3<f32>) -> f32 {
    return max(max(max(abs(m[0].x), abs(m[0].y)), max(abs(m[0].z), abs(m[1].x))),
        max(max(abs(m[1].y), abs(m[1].z)), max(max(abs(m[2].x), abs(m[2].y)), abs(m[2].z))));
}

fn finite(f: f32) -> bool {
    // By the bits (an exponent of all ones is an infinity or a NaN): WGSL lets a compiler assume
    // floats are finite, so a comparison could be folded away.
    return (bitcast<u32>(f) & 0x7f800000u) != 0x7f800000u;
}

fn mat_finite(m: mat3x3<f32>) -> bool {
    return finite(max_abs(m));
}

fn outer(a: vec3<f32>, b: vec3<f32>) -> mat3x3<f32> {
    return mat3x3<f32>(a * b.x, a * b.y, a * b.z);
}

// The rotation that best maps the rest offsets onto the current ones (Horn's quaternion: the top
// eigenvector of a symmetric 4 × 4 matrix of Apq), nearest `previous` where eigenvalues tie; as
// the CPU's `Dim3::optimal_rotation`. Quaternions are (x, y, z, w).
fn rotation_3d(apq: mat3x3<f32>, previous: vec4<f32>) -> vec4<f32> {
    let scale = max_abs(apq);
    if (!(finite(scale) && scale > 0.0)) {
        return previous;
    }
    let m = apq * (1.0 / scale);
    // S[a][b] = Σ q_a p_b = Apq(row b, column a) = m[a][b].
    let sxx = m[0][0]; let sxy = m[0][1]; let sxz = m[0][2];
    let syx = m[1][0]; let syy = m[1][1]; let syz = m[1][2];
    let szx = m[2][0]; let szy = m[2][1]; let szz = m[2][2];
    let n = mat4x4<f32>(
        vec4<f32>(sxx + syy + szz, syz - szy, szx - sxz, sxy - syx),
        vec4<f32>(syz - szy, sxx - syy - szz, sxy + syx, szx + sxz),
        vec4<f32>(szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy),
        vec4<f32>(sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz),
    );
    let eigen = jacobi(n);
    let prev = normalize(previous);
    // (w, x, y, z) from the eigenvector's components (0, 1, 2, 3), as (x, y, z, w).
    var top = eigen.values[0];
    var best = 0u;
    var largest = 0.0;
    for (var k = 0u; k < 4u; k = k + 1u) {
        largest = max(largest, abs(eigen.values[k]));
        if (eigen.values[k] > top) {
            top = eigen.values[k];
            best = k;
        }
    }
    let tie = 1e-6 * max(largest, 1e-30);
    var q = vec4<f32>(0.0);
    for (var k = 0u; k < 4u; k = k + 1u) {
        if (top - eigen.values[k] <= tie) {
            let e = eigen.vectors[k];
            let u = vec4<f32>(e.y, e.z, e.w, e.x);
            q = q + u * dot(u, prev);
        }
    }
    if (dot(q, q) < 1e-24) {
        let e = eigen.vectors[best];
        q = vec4<f32>(e.y, e.z, e.w, e.x);
    }
    q = normalize(q);
    if (dot(q, prev) < 0.0) {
        q = -q;
    }
    if (!finite(q.x + q.y + q.z + q.w)) {
        return previous;
    }
    return q;
}

fn quat_matrix(q: vec4<f32>) -> mat3x3<f32> {
    let u = normalize(q);
    let x2 = u.x + u.x;
    let y2 = u.y + u.y;
    let z2 = u.z + u.z;
    let xx = u.x * x2; let xy = u.x * y2; let xz = u.x * z2;
    let yy = u.y * y2; let yz = u.y * z2; let zz = u.z * z2;
    let wx = u.w * x2; let wy = u.w * y2; let wz = u.w * z2;
    return mat3x3<f32>(
        vec3<f32>(1.0 - (yy + zz), xy + wz, xz - wy),
        vec3<f32>(xy - wz, 1.0 - (xx + zz), yz + wx),
        vec3<f32>(xz + wy, yz - wx, 1.0 - (xx + yy)),
    );
}

// `a` scaled to unit determinant, or the rotation when the fit is inverted or collapsed; as the
// CPU's `volume_preserving`.
fn volume_preserving(a: mat3x3<f32>, r: mat3x3<f32>) -> mat3x3<f32> {
    var det = 0.0;
    var norm2 = 0.0;
    for (var c = 0u; c < globals.dims; c = c + 1u) {
        for (var k = 0u; k < globals.dims; k = k + 1u) {
            norm2 = norm2 + a[c][k] * a[c][k];
        }
    }
    var scale = 0.0;
    var root = 0.0;
    if (globals.dims == 2u) {
        det = a[0][0] * a[1][1] - a[1][0] * a[0][1];
        scale = norm2 / 2.0;
        root = sqrt(max(det, 0.0));
    } else {
        det = determinant(a);
        let t = norm2 / 3.0;
        scale = t * sqrt(t);
        // The cube root, refined by one Newton step.
        var y = pow(max(det, 1e-30), 1.0 / 3.0);
        y = y - (y * y * y - det) / (3.0 * y * y);
        root = y;
    }
    if (finite(det) && det > 1e-9 * scale && scale > 0.0) {
        return a * (1.0 / root);
    }
    return r;
}

// The rotation that best maps the rest offsets onto the current ones, from `Apq` (2D: closed
// form, kept where `Apq` has no rotation in it; 3D: Horn's quaternion), as (cos θ, sin θ) or a
// quaternion (x, y, z, w).
fn rotation_of(apq: mat3x3<f32>, previous: vec4<f32>) -> vec4<f32> {
    if (globals.dims == 2u) {
        let dot_ = apq[0][0] + apq[1][1];
        let cross_ = apq[0][1] - apq[1][0];
        let scale = max(max(abs(apq[0][0]), abs(apq[0][1])), max(abs(apq[1][0]), abs(apq[1][1])));
        let size = max(abs(dot_), abs(cross_));
        if (finite(scale) && scale > 0.0 && finite(dot_) && finite(cross_) && size > scale * 1e-12) {
            let len = sqrt(dot_ * dot_ + cross_ * cross_);
            return vec4<f32>(dot_ / len, cross_ / len, 0.0, 0.0);
        }
        return previous;
    }
    return rotation_3d(apq, previous);
}

fn rotation_matrix(rotation: vec4<f32>) -> mat3x3<f32> {
    if (globals.dims == 2u) {
        let cs = rotation.x;
        let sn = rotation.y;
        return mat3x3<f32>(vec3<f32>(cs, sn, 0.0), vec3<f32>(-sn, cs, 0.0), vec3<f32>(0.0));
    }
    return quat_matrix(rotation);
}

// The next pose of quadratic body `b` from its moment sums in `total` (`pose_from_moments`'s
// quadratic case): the centre as `fit`'s; `Apq̃ = Σ (x − c) q̃ᵀ = T̃ Aq̃q̃ + E` from the sums of
// e = (x − c) − T̃ q̃, where E = Σ e q̃ᵀ less the centre's move times `Σ q̃`; the rotation from
// its linear columns; T̃' = β Apq̃ Aq̃q̃⁻¹ + (1 − β) [R 0]. The product Apq̃ Aq̃q̃⁻¹ is taken as
// T̃ (Aq̃q̃ Aq̃q̃⁺) + E Aq̃q̃⁻¹: formed in f32 from Apq̃ itself it would lose as many digits as Aq̃q̃'s
// condition number has (squares of offsets beside offsets), here only E's small part does.
fn fit_quadratic(b: u32) {
    let p = bodies[b];
    var m = motion[b];
    if (p.count == 0u) {
        return;
    }
    let n = f32(p.count);
    let dims = globals.dims;
    let terms = p.terms;
    var cols: array<vec3<f32>, 9>;
    for (var k = 0u; k < dims; k = k + 1u) {
        cols[k] = m.t[k];
    }
    for (var k = dims; k < terms; k = k + 1u) {
        cols[k] = m.quad[k - dims].xyz;
    }
    var tsum = vec3<f32>(0.0);
    for (var k = 0u; k < terms; k = k + 1u) {
        tsum = tsum + cols[k] * quads[b].sum[k];
    }
    let rel = (vec3<f32>(total[0], total[1], total[2]) + tsum) * (1.0 / n);
    let hi0 = m.centre_hi.xyz;
    let hi = hi0 + rel;
    let back = hi - hi0;
    let lo = (hi0 - (hi - back)) + (rel - back);
    // E, column by column.
    var e: array<vec3<f32>, 9>;
    for (var k = 0u; k < terms; k = k + 1u) {
        e[k] = vec3<f32>(total[3u + k], total[12u + k], total[21u + k]) - rel * quads[b].sum[k];
    }
    var apq = mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    for (var k = 0u; k < dims; k = k + 1u) {
        var col = e[k];
        for (var j = 0u; j < terms; j = j + 1u) {
            col = col + cols[j] * quads[b].aqq[j * 9u + k];
        }
        apq[k] = col;
    }
    m.rotation = rotation_of(apq, m.rotation);
    let rm = rotation_matrix(m.rotation);
    var good = true;
    var t_cols: array<vec3<f32>, 9>;
    for (var k = 0u; k < terms; k = k + 1u) {
        var f = vec3<f32>(0.0);
        var g = vec3<f32>(0.0);
        for (var j = 0u; j < terms; j = j + 1u) {
            f = f + cols[j] * quads[b].proj[j * 9u + k];
            g = g + e[j] * quads[b].inv[j * 9u + k];
        }
        f = f + g;
        var rigid = vec3<f32>(0.0);
        if (k < dims) {
            rigid = rm[k];
        }
        t_cols[k] = f * p.beta + rigid * (1.0 - p.beta);
        good = good && finite(t_cols[k].x + t_cols[k].y + t_cols[k].z);
    }
    var t = rm;
    for (var k = 0u; k < 6u; k = k + 1u) {
        m.quad[k] = vec4<f32>(0.0);
    }
    if (good && finite(hi.x + hi.y + hi.z)) {
        for (var k = 0u; k < dims; k = k + 1u) {
            t[k] = t_cols[k];
        }
        for (var k = dims; k < terms; k = k + 1u) {
            m.quad[k - dims] = vec4<f32>(t_cols[k], 0.0);
        }
    }
    m.t = t;
    m.centre_hi = vec4<f32>(hi, 0.0);
    m.centre_lo = vec4<f32>(lo, 0.0);
    motion[b] = m;
}

// The next pose of continuous body `b` from its moment sums `s`, relative to the centre of the
// step just taken (`pose_from_moments`).
fn fit(b: u32, s: array<f32, 12>) {
    fit_plastic(b, s, mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0)), false);
}

// The inverse of `m` (2D: of its upper 2 × 2 block, the rest zero), and whether it has one.
struct Inverse {
    m: mat3x3<f32>,
    ok: bool,
}

fn inverse_of(m: mat3x3<f32>) -> Inverse {
    if (globals.dims == 2u) {
        let det = m[0][0] * m[1][1] - m[1][0] * m[0][1];
        if (!(finite(det) && det != 0.0)) {
            return Inverse(m, false);
        }
        let k = 1.0 / det;
        return Inverse(mat3x3<f32>(
            vec3<f32>(m[1][1] * k, -m[0][1] * k, 0.0),
            vec3<f32>(-m[1][0] * k, m[0][0] * k, 0.0),
            vec3<f32>(0.0),
        ), true);
    }
    let det = determinant(m);
    if (!(finite(det) && det != 0.0)) {
        return Inverse(m, false);
    }
    let k = 1.0 / det;
    // The adjugate: column c of the inverse is (row c+1 × row c+2 of m)… by cofactors.
    let c0 = cross(m[1], m[2]);
    let c1 = cross(m[2], m[0]);
    let c2 = cross(m[0], m[1]);
    return Inverse(transpose(mat3x3<f32>(c0, c1, c2)) * k, true);
}

// What a fit of a plastic body hands its plastic flow: the elastic deformation A' relative to the
// plastic rest shape, and the fitted rotation.
struct Elastic {
    a: mat3x3<f32>,
    r: mat3x3<f32>,
}

// `fit` for a body whose rest shape is `sp q` (`plastic`; `sp` its plastic state): Apq' = Apq Spᵀ
// for the rotation, A' = Apq Aqq⁻¹ Sp⁻¹ for the linear fit, and goals T' Sp q + c.
fn fit_plastic(b: u32, s: array<f32, 12>, sp: mat3x3<f32>, plastic: bool) -> Elastic {
    let p = bodies[b];
    var m = motion[b];
    let n = f32(p.count);
    if (p.count == 0u) {
        return Elastic(mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0)), mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0)));
    }
    // The sums are of e = (x − c) − T q (see `continuous_step`): Σ (x − c) = Σ e + T Σ q and
    // Σ (x − c) qᵀ = Σ e qᵀ + T Aqq.
    let t_step = m.t;
    let rel = (vec3<f32>(s[0], s[1], s[2]) + t_step * p.sum_mq.xyz) * (1.0 / n);
    // centre = hi + rel, kept exactly as a pair.
    let hi0 = m.centre_hi.xyz;
    let hi = hi0 + rel;
    let back = hi - hi0;
    let lo = (hi0 - (hi - back)) + (rel - back);
    let mxq = mat3x3<f32>(
        vec3<f32>(s[3], s[6], s[9]),
        vec3<f32>(s[4], s[7], s[10]),
        vec3<f32>(s[5], s[8], s[11]),
    ) + t_step * p.aqq;
    let apq = mxq - outer(rel, p.sum_mq.xyz);
    var deformation_of = apq * p.aqq_inv;
    var turned = apq;
    let inv = inverse_of(sp);
    let plastic_on = plastic && inv.ok;
    if (plastic_on) {
        turned = apq * transpose(sp);
        deformation_of = deformation_of * inv.m;
    }
    m.rotation = rotation_of(turned, m.rotation);
    let r = rotation_matrix(m.rotation);
    var t = r;
    if (p.deformation == LINEAR) {
        let a = volume_preserving(deformation_of, r);
        t = a * p.beta + r * (1.0 - p.beta);
    }
    if (plastic_on) {
        t = t * sp;
    }
    if (!mat_finite(t) || !finite(hi.x + hi.y + hi.z)) {
        t = r;
    }
    m.t = t;
    m.centre_hi = vec4<f32>(hi, 0.0);
    m.centre_lo = vec4<f32>(lo, 0.0);
    motion[b] = m;
    return Elastic(deformation_of, r);
}

// The symmetric pseudo-inverse of `k` (eigenvalues below 1e-5 of the largest left out), as the
// CPU's `pseudo_inverse_symmetric`.
fn pseudo_inverse(k: mat3x3<f32>) -> mat3x3<f32> {
    let eigen = jacobi(mat4x4<f32>(
        vec4<f32>(k[0], 0.0),
        vec4<f32>(k[1], 0.0),
        vec4<f32>(k[2], 0.0),
        vec4<f32>(0.0),
    ));
    var largest = 0.0;
    for (var i = 0u; i < 4u; i = i + 1u) {
        largest = max(largest, abs(eigen.values[i]));
    }
    var out = mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    if (!(finite(largest) && largest > 0.0)) {
        return out;
    }
    for (var i = 0u; i < 4u; i = i + 1u) {
        let lambda = eigen.values[i];
        if (abs(lambda) <= 1e-5 * largest) {
            continue;
        }
        let e = eigen.vectors[i].xyz;
        out = out + outer(e, e) * (1.0 / lambda);
    }
    return out;
}

// The constants of continuous body `b`'s next step from its pose and rigid motion, and the rigid
// motion carried on to the step after (`Body`'s continuous integrator).
fn prepare(b: u32) {
    let p = bodies[b];
    var m = motion[b];
    let t = m.t;
    let c = m.centre_hi.xyz;
    var bias = m.centre_lo.xyz - t * p.mean_q.xyz;
    if (p.terms != 0u) {
        // T̃ Σ q̃ / n over every term (`goal_bias`).
        var spread = vec3<f32>(0.0);
        for (var k = 0u; k < globals.dims; k = k + 1u) {
            spread = spread + t[k] * quads[b].sum[k];
        }
        for (var k = globals.dims; k < p.terms; k = k + 1u) {
            spread = spread + m.quad[k - globals.dims].xyz * quads[b].sum[k];
        }
        bias = m.centre_lo.xyz - spread * (1.0 / f32(p.count));
    }
    let ah = p.accel.xyz * p.h;
    let velocity = m.velocity.xyz;
    let momentum = m.momentum.xyz;
    m.velocity = vec4<f32>((velocity + ah) * p.drag, 0.0);
    m.momentum = vec4<f32>(momentum * p.drag, 0.0);
    let k = t * p.aqq * transpose(t);
    var w = vec3<f32>(0.0);
    if (globals.dims == 2u) {
        let trace = k[0][0] + k[1][1];
        if (trace > 0.0 && finite(trace)) {
            w = vec3<f32>(0.0, 0.0, momentum.z * (1.0 / trace));
        }
    } else {
        let trace = k[0][0] + k[1][1] + k[2][2];
        if (trace > 0.0 && finite(trace)) {
            let identity = mat3x3<f32>(
                vec3<f32>(trace, 0.0, 0.0),
                vec3<f32>(0.0, trace, 0.0),
                vec3<f32>(0.0, 0.0, trace),
            );
            w = pseudo_inverse(identity - k) * momentum;
        }
    }
    // Ω r = w × r.
    let spin = mat3x3<f32>(
        vec3<f32>(0.0, w.z, -w.y),
        vec3<f32>(-w.z, 0.0, w.x),
        vec3<f32>(w.y, -w.x, 0.0),
    );
    let share = p.damping * p.drag;
    let keep = (1.0 - p.damping) * p.drag;
    let lin = (velocity + ah) * share;
    var st: Step;
    st.t = t;
    st.quad = m.quad;
    st.centre = vec4<f32>(c, 0.0);
    st.keep = keep;
    var accel_h = ah + bias * p.pull;
    if (keep > 0.0 && !(max_abs(spin) > 1e-9)) {
        accel_h = accel_h + lin * (1.0 / keep);
        st.rigid = 0u;
    } else {
        st.rigid = 1u;
        st.lin = vec4<f32>(lin, 0.0);
        st.spin = spin * share;
    }
    st.accel_h = vec4<f32>(accel_h, 0.0);
    steps[b] = st;
    motion[b] = m;
}

// Turns the pose and rigid motion uploaded for each continuous body into its first step's
// constants.
@compute @workgroup_size(64)
fn seed(@builtin(global_invocation_id) id: vec3<u32>) {
    let b = id.x;
    if (b >= globals.bodies || bodies[b].mode != CONTINUOUS || bodies[b].physical == 1u) {
        return;
    }
    prepare(b);
}

@compute @workgroup_size(256)
fn zero(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x + id.y * globals.row;
    if (i >= globals.particles) {
        return;
    }
    let b = owner[i];
    if (b != NONE && status[b].just_rested == 1u && plan.halt == 0u) {
        for (var k = 0u; k < globals.dims; k = k + 1u) {
            v[i * globals.dims + k] = 0.0;
        }
    }
}
