// The physical world on the GPU: gravity, walls and static obstacles, as the CPU's physical step
// (`softbody::world::pipeline`) takes it. This file is compiled after `step.wgsl`, whose bindings
// and helpers it uses.
//
// A step of a physical world: `plan_step` (one thread) counts the step's substeps from the
// fastest particle, as the CPU's `World::substeps_for` does. The host records a number of
// substep slots per step; the stages of a slot past the count do nothing, and a step that needs
// more slots than were recorded halts the submission (`Plan`). Per substep slot, seven
// dispatches, each a stage of the CPU's pipeline:
//
//   physical_predict (particles) forces, predict; the first pass over walls and obstacles, each
//                                push added to the workgroup's contact patch of that surface and
//                                part; the fit's moment sums of the predicted positions
//   physical_fit     (bodies)    the pose of the predicted positions (`fit`, as the continuous
//                                mode's)
//   physical_goals   (particles) goals g = T q + c; `balance`'s sums (the goals' turn)
//   physical_turn    (bodies)    the turn the goals would give, and the goal bias
//   physical_pull    (particles) g ← g − Ω (x₀ − c'), x ← x + α (g + b − x) with its rounding;
//                                the second (settled) pass over the surfaces; v ← v + (x − x̂)/h;
//                                the rigid motion's sums
//   physical_respond (bodies)    the contact patches merged in the CPU's order; the rigid motion;
//                                Coulomb friction and restitution on the whole body
//                                (`contact_response`, Gauss–Seidel over the body's contacts)
//   physical_finish  (particles) the response given to the particles, damping towards the rigid
//                                motion, air drag; in the last substep the rest test's flag and the
//                                next step's fastest particle
//
// `bodies_step` then counts the step and applies the physical rest rule (calm for
// `REST_HOLD_STEPS` steps). Sums are f32, reduced in a fixed tree and added over workgroups in a
// fixed order; the farthest contact of a patch is the first of the farthest in the CPU's order.

struct World {
    gravity: vec4<f32>,
    lo: vec4<f32>,
    hi: vec4<f32>,
    has_bounds: u32,
    obstacles: u32,
    base: u32,
    slots: u32,
    collides: u32,
    restitution: f32,
    friction: f32,
    // The step, seconds.
    h: f32,
    // The smallest collision radius of a continuous body.
    radius: f32,
    // |gravity|.
    g: f32,
    // 2 N walls + the obstacles.
    surfaces: u32,
    // Parts of a patch: 2 in 2D, 4 in 3D.
    parts: u32,
    grid_x: u32,
    grid_y: u32,
    // Lattice region cells in the world, and threads per row of their dispatch grid.
    cells: u32,
    cell_row: u32,
}

// A static obstacle: its frame (rotation local → world and back) and shape.
struct Obstacle {
    position: vec4<f32>,
    rot: mat3x3<f32>,
    inv: mat3x3<f32>,
    // Ball: (radius); cuboid: the half extents; capsule: (half length, radius).
    size: vec4<f32>,
    // 0 ball, 1 cuboid, 2 capsule, 3 convex polygon (2D).
    kind: u32,
    // Its bounding radius about `position`.
    radius: f32,
    // A polygon's first corner in `corners`, and how many it has.
    first: u32,
    corners: u32,
}

// One physical body's constants (uploaded) and what its substep's stages hand on.
struct Phys {
    // Collision radius, stiffness (per reference step: the pull takes its substep's from the
    // tables), (|g| + |a|) h of the step, the rest shape's radius.
    radius: f32,
    stiffness: f32,
    extra: f32,
    rest_radius: f32,
    // Rest tolerances (unresolved), and the weak-damping factor of their resolution.
    tol_position: f32,
    tol_velocity: f32,
    weak: f32,
    calm: u32,
    // The goals' turn (`balance`): spin, centre, and the goal bias.
    turn_spin: mat3x3<f32>,
    turn_centre: vec4<f32>,
    bias: vec4<f32>,
    // The response: the velocity correction for the pull's rounding, the centre the response is
    // taken about, the change of V and Ω, the friction part's slide (times h), the rigid motion
    // after it.
    rounding: vec4<f32>,
    centre: vec4<f32>,
    dv: vec4<f32>,
    dw: mat3x3<f32>,
    sv: vec4<f32>,
    sw: mat3x3<f32>,
    vr: vec4<f32>,
    wr: mat3x3<f32>,
    changed: u32,
    keep: f32,
    drag: f32,
    tol_velocity2: f32,
    // Plasticity: the plastic state Sp (the rest shape is Sp q), the yield, creep (1/s) and most
    // plastic strain, and whether the body is plastic.
    plastic: mat3x3<f32>,
    yield_strain: f32,
    creep: f32,
    max_strain: f32,
    plastic_on: u32,
    // Lattice regions: whether the body has them, their half-width, its first cell in the
    // world's region grid, and its lattice's cells along x, y, z.
    regions_on: u32,
    width: u32,
    cell_first: u32,
    pad: u32,
    cell_dims: vec4<u32>,
}

// A particle's region constants (`softbody::shape::RegionLayout`): its cell, 1 / N_i, and its
// region's Σ m̃ and Σ m̃ q.
struct RegionParticle {
    cell: u32,
    inv_count: f32,
    mass: f32,
    pad: u32,
    sum_q: vec4<f32>,
}

// The step's substeps, planned on the GPU. The host sets `recorded` (the substep slots each step
// of a submission records) and clears `halt`, `done`, `needed` and `most` before each submission.
struct Plan {
    // The bits of the fastest particle's speed plus what the forces add in a step (positive
    // floats order as their bits).
    fastest: atomic<u32>,
    // This step's substeps, and whether speeds are capped (past 64 substeps' worth).
    count: u32,
    capped: u32,
    // Set when a step needed more substeps than were recorded: every stage does nothing from
    // there to the end of the submission.
    halt: u32,
    // Steps completed in this submission, the substeps the halted one needed, the most any took.
    done: u32,
    needed: u32,
    recorded: u32,
    most: u32,
}

struct Slot {
    index: u32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

@group(0) @binding(14) var<storage, read> world: World;
@group(0) @binding(15) var<storage, read> obstacles: array<Obstacle>;
@group(0) @binding(16) var<storage, read_write> phys: array<Phys>;
@group(0) @binding(17) var<storage, read_write> x0: array<f32>;
@group(0) @binding(18) var<storage, read_write> patches: array<f32>;
@group(0) @binding(19) var<storage, read_write> plan: Plan;
// Per substep count n (index n − 1): h/n, n/h; then per body the damping kept and the air drag.
@group(0) @binding(20) var<storage, read> tables: array<f32>;
// The predicted positions x̂ = x₀ + h v, as the prediction computed them: the velocity pass takes
// (x − x̂)/h from these, not from x̂ computed again (a fused multiply-add there but not here would
// differ by a rounding, which 1/h makes large).
@group(0) @binding(21) var<storage, read_write> predicted: array<f32>;
// The convex polygons' corners, each with the outward normal of the edge from it to the next:
// (x, y, nx, ny), counter-clockwise.
@group(0) @binding(22) var<storage, read> corners: array<vec4<f32>>;
// Lattice regions: per particle slot its constants and its region's last rotation; per cell of
// the world's region grid its particle (NONE: an empty cell) and body; the grid's 12 channels a
// cell, summed along one axis at a time from `grid` to `grid2` and back.
@group(0) @binding(23) var<storage, read> region_particles: array<RegionParticle>;
@group(0) @binding(24) var<storage, read> region_cells: array<vec2<u32>>;
@group(0) @binding(25) var<storage, read_write> region_rotations: array<vec4<f32>>;
@group(0) @binding(26) var<storage, read_write> grid: array<f32>;
@group(0) @binding(27) var<storage, read_write> grid2: array<f32>;
@group(1) @binding(0) var<uniform> slot: Slot;

// Floats of one contact patch: push, at (3), normal (3), carried (3), fast mass, fast speed,
// reach, far (3).
const PATCH: u32 = 16u;
const MAX_CONTACTS: u32 = 64u;
const REST_HOLD_STEPS: u32 = 8u;
const RESOLVED_STEPS: f32 = 4.0;
const EPSILON: f32 = 1.1920929e-7;

var<workgroup> touched: array<atomic<u32>, 4>;
var<workgroup> touched_now: array<u32, 4>;

fn sub_h() -> f32 {
    return tables[plan.count - 1u];
}

fn inv_h() -> f32 {
    return tables[world.slots + plan.count - 1u];
}

fn x0_of(i: u32) -> vec3<f32> {
    var out = vec3<f32>(0.0);
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        out[k] = x0[i * globals.dims + k];
    }
    return out;
}

fn put_x(i: u32, p: vec3<f32>) {
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        x[i * globals.dims + k] = p[k];
    }
}

fn put_v(i: u32, p: vec3<f32>) {
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        v[i * globals.dims + k] = p[k];
    }
}

fn put_goal(i: u32, p: vec3<f32>) {
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        goals[i * globals.dims + k] = p[k];
    }
}

// The physical body whose particles workgroup `i / 256` holds; NONE for any other.
fn physical_group(li: u32, i: u32) -> u32 {
    if (li == 0u) {
        var b = NONE;
        if (i < globals.particles) {
            b = owner[i];
        }
        if (b != NONE && (bodies[b].mode != CONTINUOUS || bodies[b].physical == 0u)) {
            b = NONE;
        }
        if (plan.halt == 1u || slot.index >= plan.count) {
            b = NONE;
        }
        group_body = b;
    }
    return workgroupUniformLoad(&group_body);
}

// The signed distance of local point `p` from obstacle `o`'s shape, and the outward normal (in
// the obstacle's frame), as the CPU's `Shape::distance`.
struct Distance {
    d: f32,
    n: vec3<f32>,
}

fn axis(k: u32, s: f32) -> vec3<f32> {
    var out = vec3<f32>(0.0);
    out[k] = s;
    return out;
}

fn length3(p: vec3<f32>) -> f32 {
    return sqrt(dot(p, p));
}

fn shape_distance(o: Obstacle, p: vec3<f32>) -> Distance {
    let up = axis(1u, 1.0);
    if (o.kind == 0u) {
        let l = length3(p);
        var n = up;
        if (l > 0.0) {
            n = p * (1.0 / l);
        }
        return Distance(l - o.size.x, n);
    }
    if (o.kind == 1u) {
        var outside = vec3<f32>(0.0);
        var any_outside = false;
        var best = -3.4028234e38;
        var best_k = 0u;
        for (var k = 0u; k < globals.dims; k = k + 1u) {
            let c = p[k];
            let q = abs(c) - o.size[k];
            if (q > 0.0) {
                outside[k] = select(q, -q, c < 0.0);
                any_outside = true;
            }
            if (q > best) {
                best = q;
                best_k = k;
            }
        }
        if (any_outside) {
            let l = length3(outside);
            return Distance(l, outside * (1.0 / l));
        }
        return Distance(best, axis(best_k, select(1.0, -1.0, p[best_k] < 0.0)));
    }
    if (o.kind == 3u) {
        return polygon_distance(o, p);
    }
    let half = o.size.x;
    let cx = clamp(p.x, -half, half);
    let d = p - axis(0u, cx);
    let l = length3(d);
    var n = up;
    if (l > 0.0) {
        n = d * (1.0 / l);
    }
    return Distance(l - o.size.y, n);
}

// A convex polygon's signed distance: the deepest edge inside, else the nearest boundary point.
fn polygon_distance(o: Obstacle, p: vec3<f32>) -> Distance {
    var best = -3.4028234e38;
    var best_i = 0u;
    for (var i = 0u; i < o.corners; i = i + 1u) {
        let c = corners[o.first + i];
        let s = dot(vec2<f32>(c.z, c.w), p.xy - c.xy);
        if (s > best) {
            best = s;
            best_i = i;
        }
    }
    let normal = corners[o.first + best_i].zw;
    if (best <= 0.0) {
        return Distance(best, vec3<f32>(normal, 0.0));
    }
    var nearest = 3.4028234e38;
    var towards = vec2<f32>(0.0, 1.0);
    for (var i = 0u; i < o.corners; i = i + 1u) {
        let a = corners[o.first + i].xy;
        let b = corners[o.first + (i + 1u) % o.corners].xy;
        let e = b - a;
        let t = clamp(dot(p.xy - a, e) / dot(e, e), 0.0, 1.0);
        let d = p.xy - (a + e * t);
        let l2 = dot(d, d);
        if (l2 < nearest) {
            nearest = l2;
            towards = d;
        }
    }
    let l = sqrt(nearest);
    if (l > 0.0) {
        return Distance(l, vec3<f32>(towards * (1.0 / l), 0.0));
    }
    return Distance(0.0, vec3<f32>(normal, 0.0));
}

// The part of a patch for a contact at offset `d` from the body's centre with normal `n`, and
// how far out across the normal it lies (`contact_patch::part`).
struct Part {
    q: u32,
    reach: f32,
}

fn part_of(d: vec3<f32>, n: vec3<f32>) -> Part {
    var ax = 0u;
    var most = -1.0;
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        let c = abs(n[k]);
        if (c > most) {
            most = c;
            ax = k;
        }
    }
    var q = 0u;
    var reach = 0.0;
    var bit = 0u;
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        if (k == ax) {
            continue;
        }
        let c = d[k];
        if (c >= 0.0) {
            q = q | (1u << bit);
        }
        reach = reach + abs(c);
        bit = bit + 1u;
    }
    return Part(q, reach);
}

// One pass of the workgroup's particles over the walls and obstacles (`collide_surfaces`):
// `p` is pushed out of each surface in turn, and each surface's pushes are reduced over the
// workgroup, per part, into this workgroup's patches of pass `pass` (0: predicted, with the
// incoming speeds of fast contacts; 1: settled). Every thread of the workgroup calls it.
fn surface_pass(li: u32, group: u32, b: u32, which: u32, mine: bool, p: ptr<function, vec3<f32>>, start: vec3<f32>, h: f32) {
    let r = phys[b].radius;
    let centre = motion[b].centre_hi.xyz;
    let threshold = 2.0 * world.g * h + 0.01 * r / h;
    let walls = 2u * globals.dims;
    let base = (group * 2u + which) * world.surfaces * world.parts;
    // A wall side found at the low side of an axis (the high side is pushed at the next slot,
    // from the same coordinate, as the CPU's `if c < lo … else if c > hi`).
    var pending = 0.0;
    for (var s = 0u; s < world.surfaces; s = s + 1u) {
        if (li < 4u) {
            atomicStore(&touched[li], 0u);
        }
        workgroupBarrier();
        var hit = false;
        var contrib: array<f32, 12>;
        var part = Part(0u, 0.0);
        if (mine) {
            var pen = 0.0;
            var n = vec3<f32>(0.0);
            var u = vec3<f32>(0.0);
            if (s < walls) {
                if (world.has_bounds == 1u) {
                    let k = s / 2u;
                    if (s % 2u == 0u) {
                        let c = (*p)[k];
                        let lo = world.lo[k] + r;
                        let hi = world.hi[k] - r;
                        pending = 0.0;
                        if (c < lo) {
                            pen = lo - c;
                            n = axis(k, 1.0);
                            hit = true;
                        } else if (c > hi) {
                            pending = c - hi;
                        }
                    } else if (pending != 0.0) {
                        pen = pending;
                        n = axis(k, -1.0);
                        hit = true;
                    }
                }
            } else {
                let o = obstacles[s - walls];
                let reach = o.radius + r;
                let dd = *p - o.position.xyz;
                if (dot(dd, dd) < reach * reach) {
                    let local = o.inv * (*p - o.position.xyz);
                    let dist = shape_distance(o, local);
                    if (dist.d < r) {
                        n = o.rot * dist.n;
                        // The obstacle's point now at p was at the same local point: a static
                        // obstacle's displacement is the frame's rounding, as on the CPU.
                        u = *p - (o.rot * local + o.position.xyz);
                        pen = r - dist.d;
                        hit = true;
                    }
                }
            }
            if (hit) {
                part = part_of(*p - centre, n);
                if (which == 0u) {
                    let incoming = -dot(*p - start - u, n) / h;
                    if (incoming > threshold) {
                        contrib[10] = 1.0;
                        contrib[11] = incoming;
                    }
                }
                *p = *p + n * pen;
                contrib[0] = pen;
                for (var k = 0u; k < 3u; k = k + 1u) {
                    contrib[1u + k] = (*p)[k] * pen;
                    contrib[4u + k] = n[k] * pen;
                    contrib[7u + k] = u[k] * pen;
                }
                atomicOr(&touched[part.q], 1u);
            }
        }
        workgroupBarrier();
        if (li < 4u) {
            touched_now[li] = atomicLoad(&touched[li]);
        }
        let flags = workgroupUniformLoad(&touched_now);
        for (var q = 0u; q < world.parts; q = q + 1u) {
            let at = (base + s * world.parts + q) * PATCH;
            if (flags[q] == 0u) {
                if (li == 0u) {
                    for (var k = 0u; k < PATCH; k = k + 1u) {
                        patches[at + k] = 0.0;
                    }
                    patches[at + 12u] = -1.0;
                }
                continue;
            }
            var own: array<f32, 12>;
            let in_part = hit && part.q == q;
            if (in_part) {
                own = contrib;
            }
            sums[li] = own;
            reduce_sums(li);
            if (li == 0u) {
                for (var k = 0u; k < 12u; k = k + 1u) {
                    patches[at + k] = sums[0][k];
                }
            }
            workgroupBarrier();
            // The farthest contact across the normal, the first of equals.
            var far: array<f32, 12>;
            far[0] = -1.0;
            if (in_part) {
                far[0] = part.reach;
                far[1] = (*p)[0];
                far[2] = (*p)[1];
                far[3] = (*p)[2];
            }
            sums[li] = far;
            workgroupBarrier();
            for (var st = 128u; st > 0u; st = st >> 1u) {
                if (li < st && sums[li + st][0] > sums[li][0]) {
                    for (var k = 0u; k < 4u; k = k + 1u) {
                        sums[li][k] = sums[li + st][k];
                    }
                }
                workgroupBarrier();
            }
            if (li == 0u) {
                for (var k = 0u; k < 4u; k = k + 1u) {
                    patches[at + 12u + k] = sums[0][k];
                }
            }
            workgroupBarrier();
        }
    }
}

// Reduces 24 sums per thread over the workgroup in two rounds of twelve; thread 0 finds them in
// `total[0..24]`.
fn reduce_24(li: u32, acc: array<f32, 24>) {
    for (var round = 0u; round < 2u; round = round + 1u) {
        var part: array<f32, 12>;
        for (var k = 0u; k < 12u; k = k + 1u) {
            part[k] = acc[round * 12u + k];
        }
        sums[li] = part;
        reduce_sums(li);
        if (li == 0u) {
            for (var k = 0u; k < 12u; k = k + 1u) {
                total[round * 12u + k] = sums[0][k];
            }
        }
        workgroupBarrier();
    }
}

// The sums of a rigid motion of one particle of unit mass at offset `d` moving at `w`:
// Σ d (3), Σ w (3), Σ d wᵀ (9, row-major), Σ d dᵀ (6: xx yy zz xy yz zx).
fn motion_terms(d: vec3<f32>, w: vec3<f32>) -> array<f32, 21> {
    var out: array<f32, 21>;
    for (var r = 0u; r < 3u; r = r + 1u) {
        out[r] = d[r];
        out[3u + r] = w[r];
        for (var c = 0u; c < 3u; c = c + 1u) {
            out[6u + 3u * r + c] = d[r] * w[c];
        }
    }
    out[15] = d.x * d.x;
    out[16] = d.y * d.y;
    out[17] = d.z * d.z;
    out[18] = d.x * d.y;
    out[19] = d.y * d.z;
    out[20] = d.z * d.x;
    return out;
}

// Body `b`'s sums of `floats` floats per workgroup partial, added over its workgroups in order
// (compensated) and over the threads in a tree: thread 0 finds them in `total[0..24]`.
// (`bodies_step` has its own loops of 12 and 30 sums: with every bound a constant, the shader
// compilers unroll them, and one loop of a variable length for all three ran twice as slow.)
fn body_total(li: u32, b: u32, floats: u32) {
    let p = bodies[b];
    var acc: array<f32, 24>;
    var lost: array<f32, 24>;
    for (var g = li; g < p.group_count; g = g + 256u) {
        let base = (p.group_first + g) * PARTIAL;
        for (var k = 0u; k < floats; k = k + 1u) {
            let y = partials[base + k] - lost[k];
            let t = acc[k] + y;
            lost[k] = (t - acc[k]) - y;
            acc[k] = t;
        }
    }
    reduce_24(li, acc);
}

// A rigid motion (`RigidMotion`) in f32: mass, centre, V, Ω, L (skew) and the inverse inertia.
struct Rigid {
    mass: f32,
    centre: vec3<f32>,
    velocity: vec3<f32>,
    spin: mat3x3<f32>,
    momentum: mat3x3<f32>,
    inverse_inertia: mat3x3<f32>,
}

fn zero3() -> mat3x3<f32> {
    return mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
}

fn skew_momentum(l: mat3x3<f32>) -> vec3<f32> {
    // l(1,2), l(2,0), l(0,1): entry (row, col) is l[col][row].
    return vec3<f32>(l[2][1], l[0][2], l[1][0]);
}

fn spin_of(inverse_inertia: mat3x3<f32>, l: mat3x3<f32>) -> mat3x3<f32> {
    if (globals.dims == 2u) {
        let w = l[1][0] * inverse_inertia[0][0];
        return mat3x3<f32>(vec3<f32>(0.0, w, 0.0), vec3<f32>(-w, 0.0, 0.0), vec3<f32>(0.0));
    }
    let w = inverse_inertia * skew_momentum(l);
    return mat3x3<f32>(
        vec3<f32>(0.0, w.z, -w.y),
        vec3<f32>(-w.z, 0.0, w.x),
        vec3<f32>(w.y, -w.x, 0.0),
    );
}

// The rigid motion of sums `s` (`motion_terms`, over `mass` particles of unit mass) relative to
// `origin` (`MotionSums::motion`).
fn rigid_of(s: array<f32, 21>, mass: f32, origin: vec3<f32>) -> Rigid {
    var out: Rigid;
    out.mass = mass;
    out.centre = origin;
    out.spin = zero3();
    out.momentum = zero3();
    out.inverse_inertia = zero3();
    out.velocity = vec3<f32>(0.0);
    if (mass <= 0.0) {
        return out;
    }
    let inv = 1.0 / mass;
    let mean = vec3<f32>(s[0], s[1], s[2]) * inv;
    let velocity = vec3<f32>(s[3], s[4], s[5]) * inv;
    let mdd = mat3x3<f32>(
        vec3<f32>(s[15], s[18], s[20]),
        vec3<f32>(s[18], s[16], s[19]),
        vec3<f32>(s[20], s[19], s[17]),
    );
    // mdv(row r, col c) = s[6 + 3 r + c].
    let mdv = mat3x3<f32>(
        vec3<f32>(s[6], s[9], s[12]),
        vec3<f32>(s[7], s[10], s[13]),
        vec3<f32>(s[8], s[11], s[14]),
    );
    let k = mdd - outer(mean * mass, mean);
    let rv = mdv - outer(mean * mass, velocity);
    let l = rv - transpose(rv);
    var ii = zero3();
    if (globals.dims == 2u) {
        let trace = k[0][0] + k[1][1];
        if (trace > 0.0 && finite(trace)) {
            ii[0][0] = 1.0 / trace;
            ii[1][1] = 1.0 / trace;
        }
    } else {
        let trace = k[0][0] + k[1][1] + k[2][2];
        if (trace > 0.0 && finite(trace)) {
            let identity = mat3x3<f32>(
                vec3<f32>(trace, 0.0, 0.0),
                vec3<f32>(0.0, trace, 0.0),
                vec3<f32>(0.0, 0.0, trace),
            );
            ii = pseudo_inverse(identity - k);
        }
    }
    out.centre = origin + mean;
    out.velocity = velocity;
    out.spin = spin_of(ii, l);
    out.momentum = l;
    out.inverse_inertia = ii;
    return out;
}

fn torque(m: Rigid, j: vec3<f32>, at: vec3<f32>) -> mat3x3<f32> {
    let r = at - m.centre;
    return outer(r, j) - outer(j, r);
}

struct Change {
    dv: vec3<f32>,
    dw: mat3x3<f32>,
}

fn impulse_change(m: Rigid, j: vec3<f32>, at: vec3<f32>) -> Change {
    if (m.mass <= 0.0) {
        return Change(vec3<f32>(0.0), zero3());
    }
    return Change(j * (1.0 / m.mass), spin_of(m.inverse_inertia, torque(m, j, at)));
}

fn inverse_mass_along(m: Rigid, d: vec3<f32>, at: vec3<f32>) -> f32 {
    if (m.mass <= 0.0) {
        return 0.0;
    }
    let c = impulse_change(m, d, at);
    return dot(c.dv + c.dw * (at - m.centre), d);
}

fn velocity_at(m: Rigid, at: vec3<f32>) -> vec3<f32> {
    return m.velocity + m.spin * (at - m.centre);
}

@compute @workgroup_size(1)
fn plan_step() {
    if (plan.halt == 1u) {
        return;
    }
    var fastest = bitcast<f32>(atomicLoad(&plan.fastest));
    if (!finite(fastest) && (bitcast<u32>(fastest) & 0x007fffffu) != 0u) {
        // f32::max drops a NaN on the CPU; an infinity stays.
        fastest = 0.0;
    }
    let base = world.base;
    var count = base;
    var capped = 0u;
    if (world.collides == 1u && finite(world.radius)) {
        let travel = max(fastest * world.h, 0.0);
        let needed = ceil(travel / world.radius);
        if (!finite(needed)) {
            count = max(64u, base);
            capped = 1u;
        } else if (needed > f32(base)) {
            capped = u32(needed > 64.0);
            count = max(u32(min(needed, 64.0)), base);
        }
    }
    if (count > plan.recorded) {
        // Fewer substep slots were recorded than this step needs: it and the rest of the
        // submission do nothing, and the host records them again with enough.
        plan.halt = 1u;
        plan.needed = count;
        return;
    }
    atomicStore(&plan.fastest, 0u);
    plan.count = count;
    plan.capped = capped;
    plan.done = plan.done + 1u;
    plan.most = max(plan.most, count);
}

@compute @workgroup_size(256)
fn physical_predict(
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let group = wid.x + wid.y * (globals.row / 256u);
    let i = group * 256u + li;
    let b = physical_group(li, i);
    if (b == NONE) {
        return;
    }
    let h = sub_h();
    let mine = i < globals.particles && owner[i] == b;
    var p = vec3<f32>(0.0);
    var start = vec3<f32>(0.0);
    if (mine) {
        var vv = v_of(i);
        vv = vv + (world.gravity.xyz + bodies[b].accel.xyz) * h;
        if (plan.capped == 1u) {
            let t = phys[b].radius / h;
            let l2 = dot(vv, vv);
            if (l2 > t * t) {
                vv = vv * (t / sqrt(l2));
            }
        }
        start = x_of(i);
        p = start + vv * h;
        put_v(i, vv);
        for (var k = 0u; k < globals.dims; k = k + 1u) {
            x0[i * globals.dims + k] = start[k];
            predicted[i * globals.dims + k] = p[k];
        }
    }
    surface_pass(li, group, b, 0u, mine, &p, start, h);
    var acc: array<f32, 12>;
    if (mine) {
        put_x(i, p);
        let q = q_of(i);
        let m = motion[b];
        let e = (p - m.centre_hi.xyz) - m.t * q;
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

// Whether workgroup `b` of a body dispatch is a physical body's, in a substep this step takes
// (thread 0 looks, all get it).
fn physical_body(li: u32, b: u32) -> bool {
    if (li == 0u) {
        let on = b < globals.bodies && bodies[b].mode == CONTINUOUS && bodies[b].physical == 1u
            && plan.halt == 0u && slot.index < plan.count;
        group_body = u32(on);
    }
    return workgroupUniformLoad(&group_body) == 1u;
}

@compute @workgroup_size(256)
fn physical_fit(
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let b = wid.x;
    if (!physical_body(li, b)) {
        return;
    }
    body_total(li, b, SUMS);
    if (li == 0u) {
        var s: array<f32, 12>;
        for (var k = 0u; k < SUMS; k = k + 1u) {
            s[k] = total[k];
        }
        var q = phys[b];
        let elastic = fit_plastic(b, s, q.plastic, q.plastic_on == 1u);
        if (q.plastic_on == 1u) {
            // The goals of this substep take the state the fit had; the flow changes the next's.
            q.plastic = plastic_flow(q, elastic, sub_h());
            phys[b] = q;
        }
    }
}

// The identity of the body's dimensions (2D: zero past the upper 2 × 2 block).
fn identity_dims() -> mat3x3<f32> {
    var id = mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    if (globals.dims == 2u) {
        id[2][2] = 0.0;
    }
    return id;
}

fn frobenius(m: mat3x3<f32>) -> f32 {
    return sqrt(dot(m[0], m[0]) + dot(m[1], m[1]) + dot(m[2], m[2]));
}

fn det_dims(m: mat3x3<f32>) -> f32 {
    if (globals.dims == 2u) {
        return m[0][0] * m[1][1] - m[1][0] * m[0][1];
    }
    return determinant(m);
}

// One step of the plastic flow (`Plasticity::update`): the strain of the elastic deformation
// past the yield creeps into the plastic state, at most `max_strain` from the identity, kept of
// unit determinant; the state is kept where the update would invert or overflow it.
fn plastic_flow(q: Phys, elastic: Elastic, h: f32) -> mat3x3<f32> {
    let sp = q.plastic;
    let id = identity_dims();
    var st = transpose(elastic.r) * elastic.a;
    st = (st + transpose(st)) * 0.5;
    let strain = st - id;
    let size = frobenius(strain);
    if (!finite(size) || size <= q.yield_strain || q.creep == 0.0) {
        return sp;
    }
    let rate = min(h * q.creep, 1.0);
    var next = (id + strain * rate) * sp;
    let off = next - id;
    let off_size = frobenius(off);
    if (off_size > q.max_strain) {
        next = id + off * (q.max_strain / off_size);
    }
    let det = det_dims(next);
    if (!(finite(det) && det > 1e-6)) {
        return sp;
    }
    var root = sqrt(det);
    if (globals.dims == 3u) {
        root = pow(det, 1.0 / 3.0);
        root = root - (root * root * root - det) / (3.0 * root * root);
    }
    next = next * (1.0 / root);
    if (!mat_finite(next)) {
        return sp;
    }
    return next;
}

@compute @workgroup_size(256)
fn physical_goals(
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let group = wid.x + wid.y * (globals.row / 256u);
    let i = group * 256u + li;
    let b = physical_group(li, i);
    if (b == NONE) {
        return;
    }
    var acc: array<f32, 24>;
    if (i < globals.particles && owner[i] == b) {
        let m = motion[b];
        let c = m.centre_hi.xyz;
        var g = m.t * q_of(i) + c;
        if (phys[b].regions_on == 1u) {
            g = region_goal(b, i, c);
        }
        put_goal(i, g);
        let terms = motion_terms(x0_of(i) - c, g - x_of(i));
        for (var k = 0u; k < 21u; k = k + 1u) {
            acc[k] = terms[k];
        }
    }
    reduce_24(li, acc);
    if (li == 0u) {
        for (var k = 0u; k < 21u; k = k + 1u) {
            partials[group * PARTIAL + k] = total[k];
        }
    }
}

@compute @workgroup_size(256)
fn physical_turn(
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let b = wid.x;
    if (!physical_body(li, b)) {
        return;
    }
    body_total(li, b, 21u);
    if (li == 0u) {
        var s: array<f32, 21>;
        for (var k = 0u; k < 21u; k = k + 1u) {
            s[k] = total[k];
        }
        let mass = f32(bodies[b].count);
        let c = motion[b].centre_hi.xyz;
        let turn = rigid_of(s, mass, c);
        // Σ (g' − x) = Σ (g − x) − Ω Σ (x₀ − c'), with c' the turn's centre as the CPU rounds it.
        let md = vec3<f32>(s[0], s[1], s[2]);
        let mv = vec3<f32>(s[3], s[4], s[5]);
        let pull = mv - turn.spin * (md - (turn.centre - c) * mass);
        var q = phys[b];
        q.turn_spin = turn.spin;
        q.turn_centre = vec4<f32>(turn.centre, 0.0);
        q.bias = vec4<f32>(0.0);
        if (mass > 0.0) {
            q.bias = vec4<f32>(pull * (-1.0 / mass), 0.0);
        }
        phys[b] = q;
    }
}

@compute @workgroup_size(256)
fn physical_pull(
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let group = wid.x + wid.y * (globals.row / 256u);
    let i = group * 256u + li;
    let b = physical_group(li, i);
    if (b == NONE) {
        return;
    }
    let h = sub_h();
    let mine = i < globals.particles && owner[i] == b;
    var p = vec3<f32>(0.0);
    var start = vec3<f32>(0.0);
    var rounding = vec3<f32>(0.0);
    if (mine) {
        let q = phys[b];
        start = x0_of(i);
        var g = vec3<f32>(0.0);
        for (var k = 0u; k < globals.dims; k = k + 1u) {
            g[k] = goals[i * globals.dims + k];
        }
        g = g - q.turn_spin * (start - q.turn_centre.xyz);
        put_goal(i, g);
        let before = x_of(i);
        // The stiffness over this substep's h (`Material::stiffness_over`), from the tables.
        let alpha = tables[2u * world.slots + (3u * b + 2u) * world.slots + plan.count - 1u];
        p = before + ((g + q.bias.xyz) - before) * alpha;
        rounding = p - before;
    }
    surface_pass(li, group, b, 1u, mine, &p, start, h);
    var acc: array<f32, 24>;
    if (mine) {
        put_x(i, p);
        var guess = vec3<f32>(0.0);
        for (var k = 0u; k < globals.dims; k = k + 1u) {
            guess[k] = predicted[i * globals.dims + k];
        }
        let vv = v_of(i) + (p - guess) * inv_h();
        put_v(i, vv);
        let terms = motion_terms(p - motion[b].centre_hi.xyz, vv);
        for (var k = 0u; k < 21u; k = k + 1u) {
            acc[k] = terms[k];
        }
        acc[21] = rounding.x;
        acc[22] = rounding.y;
        acc[23] = rounding.z;
    }
    reduce_24(li, acc);
    if (li == 0u) {
        for (var k = 0u; k < 24u; k = k + 1u) {
            partials[group * PARTIAL + k] = total[k];
        }
    }
}

// One contact of the response (`contact_response::Contact`, with a surface as the other side).
struct Contact {
    at: vec3<f32>,
    normal: vec3<f32>,
    surface: vec3<f32>,
    pushed: f32,
    bounce: f32,
    fast: bool,
    normal_impulse: f32,
    friction_impulse: vec3<f32>,
}

@compute @workgroup_size(256)
fn physical_respond(
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let b = wid.x;
    if (!physical_body(li, b)) {
        return;
    }
    let p = bodies[b];
    let h = sub_h();
    let slots = world.surfaces * world.parts;
    // Thread k merges patch slot k over the body's workgroups in the CPU's order (chunk by chunk
    // of 8192 particles: the first pass's pushes, then the second's), into the first workgroup's
    // first-pass record.
    if (li < slots) {
        var m: array<f32, 16>;
        m[12] = -1.0;
        let chunk_groups = 32u;
        for (var c0 = 0u; c0 < p.group_count; c0 = c0 + chunk_groups) {
            let c1 = min(c0 + chunk_groups, p.group_count);
            for (var which = 0u; which < 2u; which = which + 1u) {
                for (var g = c0; g < c1; g = g + 1u) {
                    let at = (((p.group_first + g) * 2u + which) * slots + li) * PATCH;
                    for (var k = 0u; k < 12u; k = k + 1u) {
                        m[k] = m[k] + patches[at + k];
                    }
                    if (patches[at + 12u] > m[12]) {
                        for (var k = 12u; k < 16u; k = k + 1u) {
                            m[k] = patches[at + k];
                        }
                    }
                }
            }
        }
        let at = ((p.group_first * 2u) * slots + li) * PATCH;
        for (var k = 0u; k < 16u; k = k + 1u) {
            patches[at + k] = m[k];
        }
    }
    storageBarrier();
    body_total(li, b, 24u);
    if (li != 0u) {
        return;
    }
    let mass = f32(p.count);
    let origin = motion[b].centre_hi.xyz;
    var s: array<f32, 21>;
    for (var k = 0u; k < 21u; k = k + 1u) {
        s[k] = total[k];
    }
    // The pull's rounding, taken back out of every velocity: V and Σ d vᵀ less their share.
    var rho = vec3<f32>(0.0);
    if (mass > 0.0) {
        rho = vec3<f32>(total[21], total[22], total[23]) * (1.0 / (mass * h));
    }
    for (var r = 0u; r < 3u; r = r + 1u) {
        s[3u + r] = s[3u + r] - rho[r] * mass;
        for (var c = 0u; c < 3u; c = c + 1u) {
            s[6u + 3u * r + c] = s[6u + 3u * r + c] - s[r] * rho[c];
        }
    }
    let before = rigid_of(s, mass, origin);
    var after = before;
    var slid_v = vec3<f32>(0.0);
    var slid_w = zero3();
    var changed = false;
    // The contacts: each patch with a push.
    var contacts: array<Contact, 64>;
    var n = 0u;
    let first = ((p.group_first * 2u) * slots) * PATCH;
    for (var k = 0u; k < slots; k = k + 1u) {
        let at = first + k * PATCH;
        let push = patches[at];
        let normal = vec3<f32>(patches[at + 4u], patches[at + 5u], patches[at + 6u]);
        let length = length3(normal);
        if (!(push > 0.0) || !(length > 0.0) || !finite(length)) {
            continue;
        }
        let fast_mass = patches[at + 10u];
        var c: Contact;
        c.bounce = 0.0;
        if (fast_mass > 0.0) {
            c.bounce = world.restitution * patches[at + 11u] / fast_mass;
        }
        if (patches[at + 12u] >= 0.0) {
            c.at = vec3<f32>(patches[at + 13u], patches[at + 14u], patches[at + 15u]);
        } else {
            c.at = vec3<f32>(patches[at + 1u], patches[at + 2u], patches[at + 3u]) * (1.0 / push);
        }
        c.normal = normal * (1.0 / length);
        c.surface = vec3<f32>(patches[at + 7u], patches[at + 8u], patches[at + 9u]) * (1.0 / (push * h));
        c.pushed = push / h;
        c.fast = fast_mass > 0.0;
        c.normal_impulse = 0.0;
        c.friction_impulse = vec3<f32>(0.0);
        contacts[n] = c;
        n = n + 1u;
    }
    let mu = world.friction;
    for (var round = 0u; round < 8u && n > 0u; round = round + 1u) {
        for (var k = 0u; k < n; k = k + 1u) {
            var c = contacts[k];
            {
                let kk = inverse_mass_along(after, c.normal, c.at);
                let vn = dot(velocity_at(after, c.at) - c.surface, c.normal);
                if (kk > 0.0) {
                    var least = 0.0;
                    if (c.fast) {
                        least = -c.pushed;
                    }
                    let sum = max(c.normal_impulse + (c.bounce - vn) / kk, least);
                    let dj = sum - c.normal_impulse;
                    c.normal_impulse = sum;
                    if (dj != 0.0) {
                        let j = c.normal * dj;
                        let ch = impulse_change(before, j, c.at);
                        after.velocity = after.velocity + ch.dv;
                        after.spin = after.spin + ch.dw;
                        if (before.mass > 0.0) {
                            after.momentum = after.momentum + torque(before, j, c.at);
                            changed = true;
                        }
                    }
                }
            }
            let rel = velocity_at(after, c.at) - c.surface;
            let tangent = rel - c.normal * dot(rel, c.normal);
            let slide = length3(tangent);
            let bound = mu * max(c.pushed + c.normal_impulse, 0.0);
            var wanted = c.friction_impulse;
            if (slide > 0.0) {
                let t = tangent * (1.0 / slide);
                let kt = inverse_mass_along(after, t, c.at);
                if (kt > 0.0) {
                    wanted = wanted - t * (slide / kt);
                }
            }
            wanted = wanted - c.normal * dot(wanted, c.normal);
            let size = length3(wanted);
            if (size > bound) {
                wanted = wanted * (bound / size);
            }
            let dj = wanted - c.friction_impulse;
            c.friction_impulse = wanted;
            if (dot(dj, dj) > 0.0) {
                let ch = impulse_change(before, dj, c.at);
                after.velocity = after.velocity + ch.dv;
                after.spin = after.spin + ch.dw;
                if (before.mass > 0.0) {
                    after.momentum = after.momentum + torque(before, dj, c.at);
                    changed = true;
                }
                slid_v = slid_v + ch.dv;
                slid_w = slid_w + ch.dw;
            }
            contacts[k] = c;
        }
    }
    var q = phys[b];
    q.rounding = vec4<f32>(rho, 0.0);
    q.centre = vec4<f32>(before.centre, 0.0);
    q.dv = vec4<f32>(after.velocity - before.velocity, 0.0);
    q.dw = after.spin - before.spin;
    q.sv = vec4<f32>(slid_v * h, 0.0);
    q.sw = slid_w * h;
    q.vr = vec4<f32>(after.velocity, 0.0);
    q.wr = after.spin;
    q.changed = u32(changed);
    q.keep = tables[2u * world.slots + 3u * b * world.slots + plan.count - 1u];
    q.drag = tables[2u * world.slots + (3u * b + 1u) * world.slots + plan.count - 1u];
    // The rest test's velocity tolerance, resolved for how far out the body is
    // (`RestTolerance::resolved`).
    let cf = motion[b].centre_hi.xyz;
    var far = 0.0;
    for (var k = 0u; k < globals.dims; k = k + 1u) {
        far = max(far, abs(cf[k]));
    }
    var tol = q.tol_velocity;
    let grid = RESOLVED_STEPS * q.weak * EPSILON * abs(far + q.rest_radius);
    if (finite(grid) && h > 0.0) {
        tol = max(tol, grid / h);
    }
    q.tol_velocity2 = tol * tol;
    phys[b] = q;
}

@compute @workgroup_size(256)
fn physical_finish(
    @builtin(local_invocation_index) li: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let group = wid.x + wid.y * (globals.row / 256u);
    let i = group * 256u + li;
    let b = physical_group(li, i);
    if (b == NONE || i >= globals.particles || owner[i] != b) {
        return;
    }
    let q = phys[b];
    var vv = v_of(i) - q.rounding.xyz;
    var p = x_of(i);
    let r = p - q.centre.xyz;
    if (q.changed == 1u) {
        vv = vv + (q.dv.xyz + q.dw * r);
        p = p + (q.sv.xyz + q.sw * r);
    }
    let rigid = q.vr.xyz + q.wr * r;
    vv = (rigid + (vv - rigid) * q.keep) * q.drag;
    put_v(i, vv);
    put_x(i, p);
    if (slot.index + 1u == plan.count) {
        let s2 = dot(vv, vv);
        if (s2 > q.tol_velocity2) {
            atomicOr(&moving[b], 1u);
        }
        atomicMax(&plan.fastest, bitcast<u32>(sqrt(s2) + q.extra));
    }
}

// ---- Lattice regions (`softbody::shape::regions`, FastLSM): each particle's region is the box of
// cells within `width` of its own, fitted rigidly; its goal is the mean of its regions' goals for
// it. Both sums over regions are box sums, taken one axis at a time: a cell sums the 2 w + 1 cells
// around it along the axis.

const CHANNELS: u32 = 12u;

// The cell of region-grid thread `id`, and its body if that body's regions run in this substep;
// NONE for any other.
struct Cell {
    c: u32,
    p: u32,
    b: u32,
}

fn region_cell(id: vec3<u32>) -> Cell {
    let c = id.x + id.y * world.cell_row;
    if (c >= world.cells || plan.halt == 1u || slot.index >= plan.count) {
        return Cell(c, NONE, NONE);
    }
    let pb = region_cells[c];
    return Cell(c, pb.x, pb.y);
}

// A particle's rest offset as its regions see it: Sp q for a plastic body.
fn region_q(b: u32, i: u32) -> vec3<f32> {
    let q = q_of(i);
    if (phys[b].plastic_on == 1u) {
        return phys[b].plastic * q;
    }
    return q;
}

// The first pass: each cell's weighted offset from the body's centre and its outer product with
// the rest offset, `m̃ (x − c)` and `m̃ (x − c) qᵀ` (row-major).
@compute @workgroup_size(256)
fn region_moments(@builtin(global_invocation_id) id: vec3<u32>) {
    let cell = region_cell(id);
    if (cell.b == NONE) {
        return;
    }
    var ch: array<f32, 12>;
    if (cell.p != NONE) {
        let w = region_particles[cell.p].inv_count;
        let xw = (x_of(cell.p) - motion[cell.b].centre_hi.xyz) * w;
        let q = region_q(cell.b, cell.p);
        for (var a = 0u; a < 3u; a = a + 1u) {
            ch[a] = xw[a];
            for (var k = 0u; k < 3u; k = k + 1u) {
                ch[3u + 3u * a + k] = xw[a] * q[k];
            }
        }
    }
    for (var k = 0u; k < CHANNELS; k = k + 1u) {
        grid[cell.c * CHANNELS + k] = ch[k];
    }
}

// The window along `axis` of cell `c` of body `b`: its first and last cell, and the stride.
struct Window {
    first: u32,
    count: u32,
    stride: u32,
}

fn window(c: u32, b: u32, axis: u32) -> Window {
    let q = phys[b];
    let local = c - q.cell_first;
    let dims = q.cell_dims.xyz;
    var stride = 1u;
    for (var k = 0u; k < axis; k = k + 1u) {
        stride = stride * dims[k];
    }
    let at = (local / stride) % dims[axis];
    let lo = select(0u, at - q.width, at >= q.width);
    let hi = min(at + q.width, dims[axis] - 1u);
    return Window(c - (at - lo) * stride, hi - lo + 1u, stride);
}

// The axis a box-sum pipeline sums along (its pipeline-overridable constant: one pipeline an
// axis). Along x and z it sums `grid` into `grid2`, along y `grid2` back into `grid`.
override AXIS: u32 = 0u;

fn box_source(i: u32) -> f32 {
    if (AXIS == 1u) {
        return grid2[i];
    }
    return grid[i];
}

@compute @workgroup_size(256)
fn region_box(@builtin(global_invocation_id) id: vec3<u32>) {
    let cell = region_cell(id);
    if (cell.b == NONE) {
        return;
    }
    let w = window(cell.c, cell.b, AXIS);
    var acc: array<f32, 12>;
    for (var t = 0u; t < w.count; t = t + 1u) {
        let src = (w.first + t * w.stride) * CHANNELS;
        for (var k = 0u; k < CHANNELS; k = k + 1u) {
            acc[k] = acc[k] + box_source(src + k);
        }
    }
    for (var k = 0u; k < CHANNELS; k = k + 1u) {
        if (AXIS == 1u) {
            grid[cell.c * CHANNELS + k] = acc[k];
        } else {
            grid2[cell.c * CHANNELS + k] = acc[k];
        }
    }
}

// Channel `k` of cell `c` after a full box sum (along every axis): in `grid` in 2D, `grid2` in 3D.
fn summed(c: u32, k: u32) -> f32 {
    if (globals.dims == 2u) {
        return grid[c * CHANNELS + k];
    }
    return grid2[c * CHANNELS + k];
}

// Each region's rigid fit from its summed moments: R (row-major) and t = c − R Σ m̃ q / Σ m̃, into
// `grid` for the second box sum; the rotation kept for the next fit.
@compute @workgroup_size(256)
fn region_fit(@builtin(global_invocation_id) id: vec3<u32>) {
    let cell = region_cell(id);
    if (cell.b == NONE) {
        return;
    }
    var ch: array<f32, 12>;
    if (cell.p != NONE) {
        let rp = region_particles[cell.p];
        let m = rp.mass;
        let mx = vec3<f32>(summed(cell.c, 0u), summed(cell.c, 1u), summed(cell.c, 2u));
        // mxq(row a, column k) = channel 3 + 3 a + k.
        let mxq = mat3x3<f32>(
            vec3<f32>(summed(cell.c, 3u), summed(cell.c, 6u), summed(cell.c, 9u)),
            vec3<f32>(summed(cell.c, 4u), summed(cell.c, 7u), summed(cell.c, 10u)),
            vec3<f32>(summed(cell.c, 5u), summed(cell.c, 8u), summed(cell.c, 11u)),
        );
        let c = mx * (1.0 / m);
        var sq = rp.sum_q.xyz;
        if (phys[cell.b].plastic_on == 1u) {
            sq = phys[cell.b].plastic * sq;
        }
        let apq = mxq - outer(c, sq);
        let rot = rotation_of(apq, region_rotations[cell.p]);
        region_rotations[cell.p] = rot;
        let r = rotation_matrix(rot);
        let t = c - r * (sq * (1.0 / m));
        for (var a = 0u; a < 3u; a = a + 1u) {
            for (var k = 0u; k < 3u; k = k + 1u) {
                ch[3u * a + k] = r[k][a];
            }
            ch[9u + a] = t[a];
        }
    }
    for (var k = 0u; k < CHANNELS; k = k + 1u) {
        grid[cell.c * CHANNELS + k] = ch[k];
    }
}

// Particle `i`'s goal from its regions (the second box sum at its cell): the mean of what they want
// for it, `(Σ R (Sp q) + Σ t) / N_i + c`.
fn region_goal(b: u32, i: u32, centre: vec3<f32>) -> vec3<f32> {
    let rp = region_particles[i];
    let c = rp.cell;
    let r = mat3x3<f32>(
        vec3<f32>(summed(c, 0u), summed(c, 3u), summed(c, 6u)),
        vec3<f32>(summed(c, 1u), summed(c, 4u), summed(c, 7u)),
        vec3<f32>(summed(c, 2u), summed(c, 5u), summed(c, 8u)),
    );
    let t = vec3<f32>(summed(c, 9u), summed(c, 10u), summed(c, 11u));
    return (r * region_q(b, i) + t) * rp.inv_count + centre;
}
