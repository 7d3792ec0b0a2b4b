//! Every limit on what a file or a parameter may ask for, in one table: `softbody params` prints
//! it and `docs/parameters.md` (generated from it) documents it.
//!
//! Each size that comes from input is checked against its limit, with checked arithmetic, before
//! anything in proportion to it is allocated or looped over, so a refusal costs next to nothing
//! (well under a second and 200 MB, whatever the numbers in the file). Beside the sizes are the
//! parameters that are fine alone but not together, and the rule that makes each pair safe.

use softbody::body::{
    MAX_BLUEPRINT_BYTES, MAX_BLUEPRINT_SIDE, MAX_CELLS, MAX_OUTLINE_POINTS, MAX_PARTICLES,
};
use softbody::world::{MAX_AUTO_SUBSTEPS, MAX_OBSTACLE_SIZE, MAX_POLYGON_VERTICES};

use crate::{
    MAX_BODIES, MAX_CUTS, MAX_DRAG_WORK, MAX_DRAGS, MAX_KEYS, MAX_MASS_RATIO, MAX_OBSTACLES,
    MAX_OUTLINE_BYTES, MAX_PARTICLE_STEPS, MAX_RIGID_BODIES, MAX_SCENE_BYTES, MAX_SCENE_CELLS,
    MAX_SCENE_PARTICLES, MAX_STEPS, MAX_TRACE_ENTRIES, MIN_PERIOD_STEPS,
};

/// One limit: what it bounds, its value, and what happens past it.
#[derive(Clone, Debug, PartialEq)]
pub struct Limit {
    /// What is limited.
    pub what: &'static str,
    /// The limit, as a number with its unit.
    pub value: String,
    /// Where it applies and what a refusal says.
    pub applies: &'static str,
}

/// The size limits (the image limits are the renderer's, listed by `softbody params` beside these).
pub fn limits() -> Vec<Limit> {
    let l = |what, value: String, applies| Limit {
        what,
        value,
        applies,
    };
    vec![
        l(
            "scene file",
            format!("{} MiB", MAX_SCENE_BYTES >> 20),
            "its length, checked before it is read; reading takes memory in proportion",
        ),
        l(
            "JSON nesting",
            "128 levels".into(),
            "serde_json's limit while a scene is read; ignored fields are skipped without recursion",
        ),
        l(
            "bodies",
            MAX_BODIES.to_string(),
            "per scene; the list is cut at the first body past it",
        ),
        l("obstacles", MAX_OBSTACLES.to_string(), "per scene"),
        l("drags", MAX_DRAGS.to_string(), "per body"),
        l(
            "cuts",
            MAX_CUTS.to_string(),
            "per body; drags and cuts together visit at most the drag work's particles",
        ),
        l("keyframes", MAX_KEYS.to_string(), "per keyframe motion"),
        l("rigid bodies", MAX_RIGID_BODIES.to_string(), "per scene"),
        l(
            "rigid shape points",
            softbody_rapier::MAX_SHAPE_POINTS.to_string(),
            "vertices, triangles or heights per rigid body's shape",
        ),
        l(
            "polygon corners",
            MAX_POLYGON_VERTICES.to_string(),
            "per convex polygon obstacle",
        ),
        l(
            "obstacle size",
            format!("{MAX_OBSTACLE_SIZE:e} world units"),
            "radius, half-extent or half-length",
        ),
        l(
            "particles per body",
            MAX_PARTICLES.to_string(),
            "points, positions, masses, and the set cells of a blueprint",
        ),
        l(
            "particles per scene",
            MAX_SCENE_PARTICLES.to_string(),
            "over all bodies, counted from the blueprints before any body is built",
        ),
        l(
            "blueprint side",
            format!("{MAX_BLUEPRINT_SIDE} cells"),
            "width, height and depth of a grid, rows of a scene's `grid`, layers of a voxel file",
        ),
        l(
            "blueprint cells",
            MAX_CELLS.to_string(),
            "width × height (× depth) of one grid, empty cells included, checked before the grid is allocated",
        ),
        l(
            "blueprint cells per scene",
            MAX_SCENE_CELLS.to_string(),
            "over all the scene's grids",
        ),
        l(
            "blueprint file",
            format!("{} MiB", MAX_BLUEPRINT_BYTES >> 20),
            "a 2D or voxel text file",
        ),
        l(
            "voxel rows",
            softbody::body::MAX_VOXEL_ROWS.to_string(),
            "rows over all the layers of a voxel text, counted as it is read",
        ),
        l(
            "3D sphere radius",
            format!("{} cells", crate::dims::MAX_SPHERE_RADIUS),
            "about 1.4 × 10^7 particles",
        ),
        l(
            "outline corners",
            MAX_OUTLINE_POINTS.to_string(),
            "over all loops of a drawn or file outline",
        ),
        l(
            "outline length",
            format!("{MAX_CELLS} spacings"),
            "the loops' length at the blueprint's spacing, checked before the lattice is walked",
        ),
        l(
            "outline file",
            format!("{} MiB", MAX_OUTLINE_BYTES >> 20),
            "`softbody blueprint from-outline`",
        ),
        l(
            "outline loops",
            crate::bounded::MAX_OUTLINE_LOOPS.to_string(),
            "loops of an outline file, counted as it is read",
        ),
        l(
            "steps",
            MAX_STEPS.to_string(),
            "`steps` or `max_steps` of a run",
        ),
        l(
            "particle-steps",
            format!("{MAX_PARTICLE_STEPS:e}"),
            "particles × `substeps` × `steps` (or × `max_steps`); the default `max_steps` of `until_rest` shrinks to fit",
        ),
        l(
            "trace",
            format!("{MAX_TRACE_ENTRIES:e} entries"),
            "bodies × steps of a run with `--trace`",
        ),
        l(
            "drag work",
            format!("{MAX_DRAG_WORK:e}"),
            "drags × the particles of their body, over the scene",
        ),
        l(
            "automatic substeps",
            MAX_AUTO_SUBSTEPS.to_string(),
            "substeps the world adds for fast obstacles",
        ),
    ]
}

/// Parameters that are fine alone but not together, and the rule for each pair.
pub const PAIRS: &[(&str, &str)] = &[
    (
        "`plasticity.creep` × `dt`",
        "the creep per step `h · creep` is capped at 1 (Müller et al. 2005 keep it in [0, 1]): a larger value would overshoot the stretch it creeps towards, so that the body never settles",
    ),
    (
        "`stiffness` × `dt` × `substeps`",
        "in the continuous mode and the physical world α is per reference step of 1/60 s and a substep of h takes α_h = α r²/(1 − α + α r²), r = h·60 (an implicit spring of k = 3600·α/(1 − α) per s²): neither dt nor the substep count, automatic substeps included, changes how stiff a body is, and α_h ≤ 1 is never unstable; the release mode keeps the thesis's α per step",
    ),
    (
        "`damping` × `dt` × `substeps`",
        "in the continuous mode damping is per reference step of 1/60 s: a step or substep of h keeps (1 − δ)^(h·60) of the velocity relative to the body's rigid motion, so neither dt nor substeps change it; air drag is per second (e^(−k h) per substep of h); the release mode keeps the thesis's δ per step",
    ),
    (
        "`dt` × `collision_radius` × speed",
        "no particle moves further than its collision radius per substep, so none passes through a wall or an obstacle: fast particles and fast obstacles add substeps (up to the automatic limit of 64); past it speeds are capped at that travel limit, and the result's `clipped` counts the particles capped and the momentum taken",
    ),
    (
        "motion `period` × `dt`",
        "a line or circle motion's period must be at least 2 steps long (Nyquist): sampled once a step, a faster motion would alias into a slower, wrong one; the error names both fields",
    ),
    (
        "`regions.width` × body size",
        "a region must not cover the whole body: the width must be under the body's extent in cells, and for point sets the cluster grid at most 4 clusters per particle (+64); the error names the width and the body's size",
    ),
    (
        "`masses` within a body",
        "the heaviest particle may be at most 10^6 times the lightest: in floating-point sums a particle lighter than that would not count at all",
    ),
];

/// The limits and the pairs as Markdown sections (for `docs/parameters.md`).
pub fn limits_markdown(extra: &[Limit]) -> String {
    let mut s = String::from(
        "## Limits\n\nEvery size that comes from input is checked against its limit before anything in proportion to it is allocated; a refusal names the field, the value and the limit.\n\n| what | limit | applies to |\n|---|---|---|\n",
    );
    for l in limits().iter().chain(extra) {
        s.push_str(&format!("| {} | {} | {} |\n", l.what, l.value, l.applies));
    }
    s.push_str("\n## Parameters that act together\n\n| pair | rule |\n|---|---|\n");
    for (pair, rule) in PAIRS {
        s.push_str(&format!("| {pair} | {rule} |\n"));
    }
    s.push_str(&format!(
        "\nMasses: at most {MAX_MASS_RATIO:e} between the heaviest and the lightest particle of a body; motion periods: at least {MIN_PERIOD_STEPS} steps.\n"
    ));
    s
}
