//! The shader's structs (`shaders/step.wgsl`), as plain data laid out as WGSL lays them out
//! (std430: `vec4` and `mat3x3` fields 16-byte aligned, a `mat3x3` as three padded columns), and
//! their values for one body.

use bytemuck::{Pod, Zeroable};
use softbody::math::SmallMatrix;
use softbody::{Body, BodyState, ContinuousStart, Deformation, Dim, Mode, Pose};

/// Threads of a particle workgroup (the shader's `@workgroup_size`); every body's particles start
/// at a multiple of it.
pub(crate) const GROUP: u32 = 256;
/// Floats in one workgroup's partial sums.
/// Floats per workgroup partial: room for quadratic goals' 30 sums.
pub(crate) const PARTIAL: usize = 32;
/// The owner of a padding slot.
pub(crate) const NONE: u32 = u32::MAX;

pub(crate) const DEFORMING: u32 = 0;
pub(crate) const MOVING: u32 = 1;
pub(crate) const AT_REST: u32 = 2;

/// A 3 × 3 matrix as WGSL's `mat3x3<f32>`: columns, each padded to four floats.
pub(crate) type Mat3 = [[f32; 4]; 3];

/// The shader's `Globals`.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct Globals {
    pub particles: u32,
    pub dims: u32,
    pub bodies: u32,
    pub row: u32,
}

/// The shader's `Body`: one body's constants.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct BodyConstants {
    pub keep: f32,
    pub pull: f32,
    pub h: f32,
    pub tol_position2: f32,
    pub tol_velocity2: f32,
    pub mode: u32,
    pub deformation: u32,
    pub beta: f32,
    pub damping: f32,
    pub drag: f32,
    pub count: u32,
    pub group_first: u32,
    pub group_count: u32,
    pub first: u32,
    pub terms: u32,
    pub physical: u32,
    pub accel_h: [f32; 4],
    pub accel: [f32; 4],
    pub sum_mq: [f32; 4],
    pub mean_q: [f32; 4],
    pub aqq: Mat3,
    pub aqq_inv: Mat3,
}

/// The shader's `Status`.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct Status {
    pub state: u32,
    pub just_rested: u32,
    pub steps: u32,
    pub rest_step: u32,
}

/// The shader's `Step` (written on the GPU; uploaded as zeros).
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct StepConstants {
    pub t: Mat3,
    pub spin: Mat3,
    pub centre: [f32; 4],
    pub accel_h: [f32; 4],
    pub lin: [f32; 4],
    pub keep: f32,
    pub rigid: u32,
    pub pad: [u32; 2],
    pub quad: [[f32; 4]; 6],
}

/// The shader's `Motion`: a continuous body's pose and rigid motion.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct MotionState {
    pub t: Mat3,
    pub centre_hi: [f32; 4],
    pub centre_lo: [f32; 4],
    pub velocity: [f32; 4],
    pub momentum: [f32; 4],
    pub rotation: [f32; 4],
    pub quad: [[f32; 4]; 6],
}

/// A quadratic body's rest moments (`Quad` in the shader), 9 × 9 row-major; `proj` is
/// `Aq̃q̃ Aq̃q̃⁺`, in f64 before it is rounded.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
pub(crate) struct QuadConstants {
    pub inv: [f32; 81],
    pub aqq: [f32; 81],
    pub proj: [f32; 81],
    pub mean: [f32; 12],
    pub sum: [f32; 12],
}

pub(crate) fn quad_of<D: Dim>(start: Option<&ContinuousStart<D>>) -> QuadConstants {
    let mut out = QuadConstants::zeroed();
    let Some(q) = start.and_then(|s| s.quadratic.as_ref()) else {
        return out;
    };
    let proj = q.aqq.mul(&q.aqq_inv);
    for r in 0..q.terms {
        for c in 0..q.terms {
            out.inv[r * 9 + c] = q.aqq_inv.get(r, c) as f32;
            out.aqq[r * 9 + c] = q.aqq.get(r, c) as f32;
            out.proj[r * 9 + c] = proj.get(r, c) as f32;
        }
        out.mean[r] = q.mean[r];
        out.sum[r] = q.sum[r] as f32;
    }
    out
}

/// `T̃`'s columns past the linear ones, for the shader's `quad`.
fn quad_columns<D: Dim>(pose: &Pose<D>) -> [[f32; 4]; 6] {
    let mut out = [[0.0f32; 4]; 6];
    if let Some(t) = &pose.quadratic {
        for (k, col) in out
            .iter_mut()
            .enumerate()
            .take(t.cols().saturating_sub(D::N))
        {
            for (r, v) in col.iter_mut().enumerate().take(D::N) {
                *v = t.get(r, D::N + k) as f32;
            }
        }
    }
    out
}

/// `v`'s components, padded with zeros to four.
pub(crate) fn vec4<D: Dim>(v: D::Vector) -> [f32; 4] {
    std::array::from_fn(|k| if k < D::N { D::component(v, k) } else { 0.0 })
}

fn dvec4<D: Dim>(v: D::DVector) -> [f32; 4] {
    std::array::from_fn(|k| {
        if k < D::N {
            D::dcomponent(v, k) as f32
        } else {
            0.0
        }
    })
}

pub(crate) fn mat3<D: Dim>(m: D::DMatrix) -> Mat3 {
    std::array::from_fn(|c| {
        std::array::from_fn(|r| {
            if r < D::N && c < D::N {
                D::dmat_get(m, r, c) as f32
            } else {
                0.0
            }
        })
    })
}

/// The status of `body` as the shader keeps it.
pub(crate) fn status_of<D: Dim>(body: &Body<D>) -> Status {
    Status {
        state: match body.state() {
            BodyState::Deforming => DEFORMING,
            BodyState::Moving => MOVING,
            BodyState::AtRest { .. } => AT_REST,
        },
        just_rested: 0,
        steps: 0,
        rest_step: 0,
    }
}

/// The constants of `body` stepped by `h`, its particles from slot `first` on; `start` is where
/// a continuous body's next step starts.
pub(crate) fn constants_of<D: Dim>(
    body: &Body<D>,
    start: Option<&ContinuousStart<D>>,
    h: f32,
    first: u32,
) -> BodyConstants {
    let continuous = body.mode() == Mode::Continuous;
    let c = if continuous {
        body.continuous_constants(h)
    } else {
        body.release_constants(h)
    };
    let m = body.material();
    let count = body.len() as u32;
    let terms = start
        .and_then(|s| s.quadratic.as_ref())
        .map_or(0, |q| q.terms as u32);
    let (aqq, aqq_inv, sum_mq) = match start {
        Some(s) => (s.aqq, s.aqq_inv, s.sum_mq),
        None => (D::dmat_zero(), D::dmat_zero(), D::DVector::default()),
    };
    let total = body.rest().total_mass().max(f64::MIN_POSITIVE);
    BodyConstants {
        keep: c.keep,
        pull: c.pull,
        h,
        tol_position2: c.tolerance.position * c.tolerance.position,
        tol_velocity2: c.tolerance.velocity * c.tolerance.velocity,
        mode: u32::from(body.mode() == Mode::Continuous),
        deformation: u32::from(matches!(m.deformation, Deformation::Linear { .. })),
        beta: m.deformation.beta(),
        damping: if continuous {
            m.damping_over(h)
        } else {
            m.damping
        },
        drag: libm::expf(-m.air_drag * h),
        count,
        group_first: first / GROUP,
        group_count: count.div_ceil(GROUP),
        first,
        terms,
        physical: 0,
        accel_h: vec4::<D>(c.accel_h),
        accel: vec4::<D>(body.acceleration()),
        sum_mq: dvec4::<D>(sum_mq),
        mean_q: dvec4::<D>(sum_mq * (1.0 / total)),
        aqq: mat3::<D>(aqq),
        aqq_inv: mat3::<D>(aqq_inv),
    }
}

/// The pose and rigid motion a continuous body's next step starts from (zeros for a
/// release-mode body, `None`).
pub(crate) fn motion_of<D: Dim>(start: Option<&ContinuousStart<D>>) -> MotionState {
    let Some(s) = start else {
        return MotionState::zeroed();
    };
    let l = |r, c| D::dmat_get(s.angular_momentum, r, c) as f32;
    let momentum = if D::N == 2 {
        [0.0, 0.0, l(0, 1), 0.0]
    } else {
        [l(1, 2), l(2, 0), l(0, 1), 0.0]
    };
    MotionState {
        velocity: dvec4::<D>(s.velocity),
        momentum,
        ..motion_of_pose(&s.pose)
    }
}

/// The motion state holding `pose` (no rigid motion): where a physical body's first substep
/// starts its fit from.
pub(crate) fn motion_of_pose<D: Dim>(pose: &Pose<D>) -> MotionState {
    let hi = D::narrow(pose.centre);
    let lo = pose.centre - D::widen(hi);
    let rotation = D::rotation_components(pose.rotation);
    let rotation = if D::N == 2 {
        [
            libm::cos(rotation[0]) as f32,
            libm::sin(rotation[0]) as f32,
            0.0,
            0.0,
        ]
    } else {
        // (w, x, y, z) as (x, y, z, w).
        [
            rotation[1] as f32,
            rotation[2] as f32,
            rotation[3] as f32,
            rotation[0] as f32,
        ]
    };
    MotionState {
        t: mat3::<D>(pose.linear),
        centre_hi: vec4::<D>(hi),
        centre_lo: dvec4::<D>(lo),
        velocity: [0.0; 4],
        momentum: [0.0; 4],
        rotation,
        quad: quad_columns(pose),
    }
}

/// The pose a continuous body's `motion` holds: the centre as the exact sum of its two halves,
/// the rotation, `T`.
/// The pose the GPU holds for a body; `terms` is its quadratic basis' length (0: none).
pub(crate) fn pose_of<D: Dim>(motion: &MotionState, terms: usize) -> Pose<D> {
    let centre: Vec<f64> = (0..D::N)
        .map(|k| f64::from(motion.centre_hi[k]) + f64::from(motion.centre_lo[k]))
        .collect();
    let r = motion.rotation.map(f64::from);
    let rotation = if D::N == 2 {
        D::rotation_from_components(&[libm::atan2(r[1], r[0])])
    } else {
        // (x, y, z, w) as (w, x, y, z).
        D::rotation_from_components(&[r[3], r[0], r[1], r[2]])
    };
    Pose {
        centre: D::dfrom_slice(&centre),
        rotation,
        linear: D::dmat_from_fn(|row, col| f64::from(motion.t[col][row])),
        quadratic: (terms > 0).then(|| {
            let mut t = SmallMatrix::zeros(D::N, terms);
            for r in 0..D::N {
                for c in 0..terms {
                    let v = if c < D::N {
                        motion.t[c][r]
                    } else {
                        motion.quad[c - D::N][r]
                    };
                    t.set(r, c, f64::from(v));
                }
            }
            t
        }),
    }
}
