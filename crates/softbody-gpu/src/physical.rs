//! The physical world's data on the GPU (`shaders/physical.wgsl`): the world's constants, its
//! static obstacles, each body's physical state, and the tables of a substep count's constants.

use bytemuck::{Pod, Zeroable};
use softbody::world::{Motion, Shape};
use softbody::{Body, Deformation, Dim, Mode, Pose, World};

use crate::layout::{Mat3, mat3, vec4};

/// The most substeps a world's step may take on the GPU (the CPU's
/// [`softbody::world::MAX_AUTO_SUBSTEPS`], and the substeps setting's maximum).
pub(crate) const MAX_SLOTS: u32 = 64;
/// The most contact patches a body may have (surfaces × parts): the response keeps them in one
/// thread's memory.
pub(crate) const MAX_PATCHES: usize = 64;
/// Floats of one contact patch record.
pub(crate) const PATCH: usize = 16;

/// The shader's `World`.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct WorldConstants {
    pub gravity: [f32; 4],
    pub lo: [f32; 4],
    pub hi: [f32; 4],
    pub has_bounds: u32,
    pub obstacles: u32,
    pub base: u32,
    pub slots: u32,
    pub collides: u32,
    pub restitution: f32,
    pub friction: f32,
    pub h: f32,
    pub radius: f32,
    pub g: f32,
    pub surfaces: u32,
    pub parts: u32,
    pub grid_x: u32,
    pub grid_y: u32,
    pub cells: u32,
    pub cell_row: u32,
}

/// The shader's `Obstacle`.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct ObstacleConstants {
    pub position: [f32; 4],
    pub rot: Mat3,
    pub inv: Mat3,
    pub size: [f32; 4],
    pub kind: u32,
    pub radius: f32,
    pub first: u32,
    pub corners: u32,
}

/// The shader's `Phys`.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct PhysState {
    pub radius: f32,
    /// The stiffness per reference step; the pull takes its substep's own from the tables.
    pub stiffness: f32,
    pub extra: f32,
    pub rest_radius: f32,
    pub tol_position: f32,
    pub tol_velocity: f32,
    pub weak: f32,
    pub calm: u32,
    pub turn_spin: Mat3,
    pub turn_centre: [f32; 4],
    pub bias: [f32; 4],
    pub rounding: [f32; 4],
    pub centre: [f32; 4],
    pub dv: [f32; 4],
    pub dw: Mat3,
    pub sv: [f32; 4],
    pub sw: Mat3,
    pub vr: [f32; 4],
    pub wr: Mat3,
    pub changed: u32,
    pub keep: f32,
    pub drag: f32,
    pub tol_velocity2: f32,
    pub plastic: Mat3,
    pub yield_strain: f32,
    pub creep: f32,
    pub max_strain: f32,
    pub plastic_on: u32,
    pub regions_on: u32,
    pub width: u32,
    pub cell_first: u32,
    pub pad: u32,
    pub cell_dims: [u32; 4],
}

/// The shader's `RegionParticle`.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct RegionParticle {
    pub cell: u32,
    pub inv_count: f32,
    pub mass: f32,
    pub pad: u32,
    pub sum_q: [f32; 4],
}

/// Every body's lattice regions laid out for the GPU: per particle slot its constants, per cell
/// of the world's region grid its particle slot (or `NONE`) and body, and where each body's cells
/// start.
pub(crate) struct RegionData {
    pub particles: Vec<RegionParticle>,
    pub cells: Vec<[u32; 2]>,
    /// Per body: its first cell, and its lattice's dimensions (zeros without regions).
    pub first: Vec<(u32, [u32; 3])>,
}

/// The region data of `world`'s bodies, whose particles start at the slots `ranges` gives, in a
/// world of `slots` particle slots (at least one entry each, for bindable buffers).
pub(crate) fn region_data<D: Dim>(
    world: &World<D>,
    ranges: &[(usize, usize)],
    slots: usize,
) -> RegionData {
    let mut particles = vec![RegionParticle::zeroed(); slots.max(1)];
    let mut cells: Vec<[u32; 2]> = Vec::new();
    let mut first = Vec::with_capacity(ranges.len());
    for (b, (body, &(start, _))) in world.bodies().iter().zip(ranges).enumerate() {
        let Some(layout) = body.region_layout().filter(|_| is_physical(world, body)) else {
            first.push((0, [0; 3]));
            continue;
        };
        let at = cells.len();
        let count: usize = layout.dims.iter().product();
        cells.resize(at + count, [crate::layout::NONE, b as u32]);
        for (i, &c) in layout.cell_of.iter().enumerate() {
            cells[at + c as usize][0] = (start + i) as u32;
            let q = layout.region_sum_q[i];
            particles[start + i] = RegionParticle {
                cell: (at + c as usize) as u32,
                inv_count: layout.inv_count[i] as f32,
                mass: layout.region_mass[i] as f32,
                pad: 0,
                sum_q: std::array::from_fn(|k| {
                    if k < D::N {
                        D::dcomponent(q, k) as f32
                    } else {
                        0.0
                    }
                }),
            };
        }
        first.push((at as u32, layout.dims.map(|d| d as u32)));
    }
    if cells.is_empty() {
        cells.push([crate::layout::NONE, crate::layout::NONE]);
    }
    RegionData {
        particles,
        cells,
        first,
    }
}

/// The shader's `Plan`.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct PlanState {
    pub fastest: u32,
    pub count: u32,
    pub capped: u32,
    pub halt: u32,
    pub done: u32,
    pub needed: u32,
    pub recorded: u32,
    pub most: u32,
}

/// Why `world`'s physical step cannot run on the GPU yet, if it cannot.
pub(crate) fn physical_refusal<D: Dim>(world: &World<D>) -> Option<String> {
    let settings = world.settings();
    if settings.particle_collisions {
        return Some("collisions between particles of different bodies".into());
    }
    for (j, o) in world.obstacles().iter().enumerate() {
        if !matches!(o.motion(), Motion::Static) {
            return Some(format!("obstacle {j}'s scripted path (moving obstacles)"));
        }
    }
    let patches = surfaces::<D>(world) * parts::<D>();
    if patches > MAX_PATCHES {
        return Some(format!(
            "{} obstacles in a physical world (at most {} in {}D)",
            world.obstacles().len(),
            MAX_PATCHES / parts::<D>() - 2 * D::N,
            D::N
        ));
    }
    for (i, b) in world.bodies().iter().enumerate() {
        if b.mode() == Mode::Continuous && b.region_width().is_some() && b.region_layout().is_none()
        {
            return Some(format!(
                "body {i}'s regions over a point set (clusters, not lattice boxes)"
            ));
        }
    }
    for (i, b) in world.bodies().iter().enumerate() {
        if is_physical(world, b)
            && matches!(b.material().deformation, Deformation::Quadratic { .. })
        {
            return Some(format!(
                "body {i}'s quadratic goals in a physical world (gravity, walls, obstacles) or with regions"
            ));
        }
    }
    None
}

/// Surfaces a body can touch: 2 N wall sides, then the obstacles.
pub(crate) fn surfaces<D: Dim>(world: &World<D>) -> usize {
    2 * D::N + world.obstacles().len()
}

/// Parts of a contact patch: 2 in 2D, 4 in 3D.
pub(crate) fn parts<D: Dim>() -> usize {
    1 << (D::N - 1)
}

/// A `D::Matrix` as WGSL's `mat3x3`: column k is `m` times the k-th axis (exact).
fn mat3_f32<D: Dim>(m: D::Matrix) -> Mat3 {
    std::array::from_fn(|c| {
        if c >= D::N {
            return [0.0; 4];
        }
        let mut e = [0.0f32; 3];
        e[c] = 1.0;
        vec4::<D>(m * D::from_slice(&e[..D::N]))
    })
}

/// The world's constants of a step of `h`, recording `slots` substep slots, for a particle
/// dispatch grid of `grid` workgroups.
pub(crate) fn world_constants<D: Dim>(
    world: &World<D>,
    h: f32,
    slots: u32,
    grid: (u32, u32),
) -> WorldConstants {
    let s = world.settings();
    let (lo, hi) = match &s.bounds {
        Some(b) => (vec4::<D>(b.min), vec4::<D>(b.max)),
        None => ([0.0; 4], [0.0; 4]),
    };
    let radius = world
        .bodies()
        .iter()
        .filter(|b| b.mode() == Mode::Continuous)
        .map(Body::collision_radius)
        .fold(f32::INFINITY, f32::min);
    // A world that is not physical steps its plastic bodies as the CPU steps a body alone: one
    // substep, nothing to collide with.
    let base = if world.is_physical() {
        s.substeps.max(1)
    } else {
        1
    };
    WorldConstants {
        gravity: vec4::<D>(s.gravity),
        lo,
        hi,
        has_bounds: u32::from(s.bounds.is_some()),
        obstacles: world.obstacles().len() as u32,
        base,
        slots,
        collides: u32::from(s.bounds.is_some() || !world.obstacles().is_empty()),
        restitution: s.restitution,
        friction: s.friction,
        h,
        radius,
        g: D::length_squared(s.gravity).sqrt(),
        surfaces: surfaces::<D>(world) as u32,
        parts: parts::<D>() as u32,
        grid_x: grid.0,
        grid_y: grid.1,
        cells: 0,
        cell_row: 0,
    }
}

/// Whether body `b` of `world` takes the physical step: a continuous body in a physical world, or a
/// plastic one or one with regions in any world (as the CPU's `Body::step` takes it alone).
pub(crate) fn is_physical<D: Dim>(world: &World<D>, b: &Body<D>) -> bool {
    b.mode() == Mode::Continuous
        && (world.is_physical() || b.plasticity().is_some() || b.region_width().is_some())
}

/// Substep slots a step records: as many as the world may take.
pub(crate) fn slots_of<D: Dim>(world: &World<D>) -> u32 {
    let s = world.settings();
    if !world.is_physical() {
        return 1;
    }
    let base = s.substeps.max(1);
    if s.bounds.is_some() || !world.obstacles().is_empty() {
        MAX_SLOTS.max(base)
    } else {
        base
    }
}

/// The world's obstacles (at least one entry, for a bindable buffer), and its polygons' corners
/// with their edges' normals (at least one).
pub(crate) fn obstacle_constants<D: Dim>(
    world: &World<D>,
) -> (Vec<ObstacleConstants>, Vec<[f32; 4]>) {
    let mut corners = Vec::new();
    let mut out: Vec<ObstacleConstants> = world
        .obstacles()
        .iter()
        .map(|o| {
            let first = corners.len() as u32;
            let (rot, inv) = D::rotation_z(o.angle());
            let (kind, size) = match o.shape() {
                Shape::Ball { radius } => (0, [*radius, 0.0, 0.0, 0.0]),
                Shape::Cuboid { half } => (1, vec4::<D>(*half)),
                Shape::Capsule {
                    half_length,
                    radius,
                } => (2, [*half_length, *radius, 0.0, 0.0]),
                Shape::Convex { vertices, normals } => {
                    for (v, n) in vertices.iter().zip(normals) {
                        let (v, n) = (vec4::<D>(*v), vec4::<D>(*n));
                        corners.push([v[0], v[1], n[0], n[1]]);
                    }
                    (3, [0.0; 4])
                }
            };
            ObstacleConstants {
                position: vec4::<D>(o.position()),
                rot: mat3_f32::<D>(rot),
                inv: mat3_f32::<D>(inv),
                size,
                kind,
                radius: o.shape().bounding_radius(),
                first,
                corners: corners.len() as u32 - first,
            }
        })
        .collect();
    if out.is_empty() {
        out.push(ObstacleConstants::zeroed());
    }
    if corners.is_empty() {
        corners.push([0.0; 4]);
    }
    (out, corners)
}

/// Body `b`'s physical state at upload, for a step of `h`.
pub(crate) fn phys_of<D: Dim>(world: &World<D>, b: &Body<D>, h: f32) -> PhysState {
    let g = D::length_squared(world.settings().gravity).sqrt();
    let a = D::length_squared(b.acceleration()).sqrt();
    let m = b.material();
    let tol = b.rest_tolerance();
    let weak = if m.damping > 0.0 {
        (0.02 / m.damping).sqrt().max(1.0)
    } else {
        1.0
    };
    PhysState {
        radius: b.collision_radius(),
        stiffness: m.stiffness,
        extra: (g + a) * h,
        rest_radius: b.rest().radius(),
        tol_position: tol.position,
        tol_velocity: tol.velocity,
        weak,
        calm: b.calm_steps(),
        plastic: mat3::<D>(b.plastic_deformation()),
        yield_strain: b.plasticity().map_or(0.0, |p| p.yield_strain),
        creep: b.plasticity().map_or(0.0, |p| p.creep),
        max_strain: b.plasticity().map_or(0.0, |p| p.max),
        plastic_on: u32::from(b.plasticity().is_some()),
        regions_on: u32::from(b.region_layout().is_some()),
        width: b.region_layout().map_or(0, |l| l.width as u32),
        ..PhysState::zeroed()
    }
}

/// The fastest particle of the world's continuous bodies plus what the forces add in a step of
/// `h`, as the CPU's substep count takes it, as bits.
pub(crate) fn fastest_of<D: Dim>(world: &World<D>, h: f32) -> u32 {
    let g = D::length_squared(world.settings().gravity).sqrt();
    world
        .bodies()
        .iter()
        .filter(|b| b.mode() == Mode::Continuous)
        .map(|b| {
            let a = D::length_squared(b.acceleration()).sqrt();
            b.max_speed() + (g + a) * h
        })
        .fold(0.0f32, f32::max)
        .to_bits()
}

/// The substep tables: for each count n of `slots` (index n − 1) h/n and n/h, then per body
/// the damping a substep keeps, its air drag and its stiffness over the substep, as the CPU's
/// `finish` and `shape_match` compute them.
pub(crate) fn tables_of<D: Dim>(world: &World<D>, h: f32, slots: u32) -> Vec<f32> {
    let s = slots as usize;
    let mut out = Vec::with_capacity(s * (2 + 3 * world.bodies().len()));
    let hs: Vec<f32> = (1..=slots).map(|n| h / n as f32).collect();
    out.extend(&hs);
    out.extend(hs.iter().map(|&hs| 1.0 / hs));
    for b in world.bodies() {
        let m = b.material();
        out.extend(hs.iter().map(|&hs| m.keep_over(hs)));
        out.extend(hs.iter().map(|&hs| libm::expf(-m.air_drag * hs)));
        out.extend(hs.iter().map(|&hs| m.stiffness_over(hs)));
    }
    out
}

/// The pose a physical body starts its first substep from: its last fit.
pub(crate) fn start_pose<D: Dim>(b: &Body<D>) -> Pose<D> {
    *b.pose()
}
