use nalgebra::Vector3;

/// A 6 × n geometric Jacobian (rows: linear velocity x, y, z, then angular velocity x, y, z;
/// one column per actuated joint), stored column-major in a reusable buffer.
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobian {
    data: Vec<f64>,
    cols: usize,
}

impl Jacobian {
    /// A zero Jacobian with `cols` columns.
    pub fn zeros(cols: usize) -> Jacobian {
        Jacobian {
            data: vec![0.0; 6 * cols],
            cols,
        }
    }

    /// Number of columns (joints).
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Entry at `row` (0..6) and `col`.
    pub fn get(&self, row: usize, col: usize) -> f64 {
        self.data[6 * col + row]
    }

    /// The linear part of column `col`.
    pub fn linear(&self, col: usize) -> Vector3<f64> {
        Vector3::from_column_slice(&self.data[6 * col..6 * col + 3])
    }

    /// The angular part of column `col`.
    pub fn angular(&self, col: usize) -> Vector3<f64> {
        Vector3::from_column_slice(&self.data[6 * col + 3..6 * col + 6])
    }

    /// Column `col` as a slice of 6.
    pub fn column(&self, col: usize) -> &[f64] {
        &self.data[6 * col..6 * col + 6]
    }

    pub(crate) fn clear(&mut self) {
        self.data.iter_mut().for_each(|v| *v = 0.0);
    }

    pub(crate) fn add_to_column(&mut self, col: usize, lin: Vector3<f64>, ang: Vector3<f64>) {
        let c = &mut self.data[6 * col..6 * col + 6];
        c[0] += lin.x;
        c[1] += lin.y;
        c[2] += lin.z;
        c[3] += ang.x;
        c[4] += ang.y;
        c[5] += ang.z;
    }
}
