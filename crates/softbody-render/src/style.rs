//! Colours and sizes: the one definition of how a body looks.

/// An sRGB colour with alpha, 8 bits per channel.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Rgba(pub [u8; 4]);

impl Rgba {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Rgba([r, g, b, 255])
    }

    /// The same colour with alpha `a`.
    pub const fn with_alpha(self, a: u8) -> Self {
        Rgba([self.0[0], self.0[1], self.0[2], a])
    }
}

/// How bodies are drawn. [`Style::default`] is the look of the app and of `softbody render`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Style {
    /// The plain background.
    pub background: Rgba,
    /// Particles.
    pub particle: Rgba,
    /// A highlighted particle (the one under the cursor, or grabbed).
    pub highlight: Rgba,
    /// Goal positions overlay.
    pub goal: Rgba,
    /// Rest shape at the fitted pose overlay.
    pub rest: Rgba,
    /// Centre of mass overlay.
    pub centre: Rgba,
    /// Rigid obstacles.
    pub obstacle: Rgba,
    /// The space outside the walls.
    pub outside: Rgba,
    /// Particle diameter in pixels (the thesis drew enlarged points).
    pub point_size: f32,
    /// Bodies with more particles than this are drawn as plain squares, without anti-aliasing, to
    /// keep hundreds of thousands of particles at interactive frame rates.
    pub fast_points_above: usize,
}

impl Default for Style {
    fn default() -> Self {
        Self {
            background: Rgba::rgb(22, 24, 30),
            particle: Rgba::rgb(242, 177, 52),
            highlight: Rgba::rgb(255, 255, 255),
            goal: Rgba::rgb(90, 200, 250),
            rest: Rgba::rgb(140, 140, 165),
            centre: Rgba::rgb(255, 90, 90),
            obstacle: Rgba::rgb(98, 108, 128),
            outside: Rgba::rgb(40, 44, 54),
            point_size: 4.0,
            fast_points_above: 50_000,
        }
    }
}
