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

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.cells.capacity() * 4
    }
}
