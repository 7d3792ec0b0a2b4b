//! The lattice a blueprint body was built on.

/// Where each particle of a blueprint body sits on its grid: the lattice that
/// [lattice regions](crate::Body::set_regions) sum over. Cells are numbered row-major, x fastest
/// (`index = row × width + column` in 2D; layer by layer in 3D).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Lattice {
    dims: [usize; 3],
    cells: Vec<u32>,
}

impl Lattice {
    /// A lattice of `dims` cells (unused axes 1) holding particle `i` at cell `cells[i]`.
    pub(crate) fn new(dims: [usize; 3], cells: Vec<u32>) -> Self {
        Self { dims, cells }
    }

    /// Cells along each axis (1 for axes the body does not have).
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.dims.iter().product()
    }

    /// The cell of every particle, in particle order.
    pub fn cells(&self) -> &[u32] {
        &self.cells
    }

    /// The lattice coordinates of cell `c`.
    pub fn coords(&self, c: u32) -> [usize; 3] {
        let c = c as usize;
        [
            c % self.dims[0],
            (c / self.dims[0]) % self.dims[1],
            c / (self.dims[0] * self.dims[1]),
        ]
    }

    /// The lattice of the particles `members` (indices into this lattice's particles), cut to
    /// their bounding box: a piece broken off a body sums its regions over its own box only.
    pub(crate) fn crop(&self, members: &[u32]) -> Lattice {
        let mut lo = [usize::MAX; 3];
        let mut hi = [0usize; 3];
        for &i in members {
            let p = self.coords(self.cells[i as usize]);
            for a in 0..3 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        let dims = [0, 1, 2].map(|a| hi[a] + 1 - lo[a]);
        let cells = members
            .iter()
            .map(|&i| {
                let p = self.coords(self.cells[i as usize]);
                ((p[0] - lo[0]) + dims[0] * ((p[1] - lo[1]) + dims[1] * (p[2] - lo[2]))) as u32
            })
            .collect();
        Lattice { dims, cells }
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.cells.capacity() * 4
    }
}
