//! The per-state computations behind the `Model` methods: one [`Kernel`] per method, each a
//! call of an `optctl_dyn` algorithm on the shared model and a per-thread [`Workspace`],
//! written into one output block (a row-major vector or matrix). No allocation.

use nalgebra::DMatrix;
use optctl_dyn::algorithms::{
    coriolis_matrix, crba, forward_dynamics, gravity, mass_matrix_derivative, rnea,
};
use optctl_dyn::regressor::{regressor_paper, regressor_slotine_li, regressor_standard};
use optctl_dyn::{Data, Model};

/// The workspace of one thread: the algorithms' [`Data`], regressor storage and the
/// buffers strided inputs are gathered into.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// Workspace of the algorithms.
    pub data: Data<f64>,
    /// A regressor, `n x p`.
    pub y: DMatrix<f64>,
    /// Gather buffers for up to four input vectors.
    pub scratch: [Vec<f64>; 4],
}

impl Workspace {
    /// A workspace for `model`.
    pub fn new(model: &Model<f64>) -> Self {
        let n = model.dof();
        Workspace {
            data: Data::new(model),
            y: DMatrix::zeros(n, model.num_params()),
            scratch: std::array::from_fn(|_| vec![0.0; n]),
        }
    }
}

/// One `Model` method, per state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kernel {
    /// `tau = M(q) qdd + C(q, qd) qd + G(q)`, eq (1), by the RNEA.
    Rnea,
    /// `M(q)` by the CRBA.
    MassMatrix,
    /// The Christoffel-consistent `C(q, qd)` (`Mdot - 2C` skew).
    Coriolis,
    /// `G(q)`.
    Gravity,
    /// `Mdot(q, qd)`.
    Mdot,
    /// `qdd = M^-1 (tau - C qd - G)`.
    ForwardDynamics,
    /// `Y(q, qd, qdd)` with `M qdd + C qd + G = Y theta`.
    Regressor,
    /// `Y(q, qd, v, a)` with `M a + C(q, qd) v + G = Y theta`.
    RegressorSlotineLi,
    /// Eq (47): `Y(q, qd, a, z)` with `M a - 1/2 Mdot z + t11 (C qd + G) = Y theta`.
    RegressorPaper {
        /// The scalar of `T11 = t11 I`.
        t11: f64,
    },
}

impl Kernel {
    /// The names of the per-state input vectors, in call order.
    pub fn inputs(self) -> &'static [&'static str] {
        match self {
            Kernel::Rnea | Kernel::Regressor => &["q", "qd", "qdd"],
            Kernel::MassMatrix | Kernel::Gravity => &["q"],
            Kernel::Coriolis | Kernel::Mdot => &["q", "qd"],
            Kernel::ForwardDynamics => &["q", "qd", "tau"],
            Kernel::RegressorSlotineLi => &["q", "qd", "v", "a"],
            Kernel::RegressorPaper { .. } => &["q", "qd", "a", "z"],
        }
    }

    /// The shape of one state's result for `n` coordinates and `p` parameters.
    pub fn out_shape(self, n: usize, p: usize) -> OutShape {
        match self {
            Kernel::Rnea | Kernel::Gravity | Kernel::ForwardDynamics => OutShape::Vector(n),
            Kernel::MassMatrix | Kernel::Coriolis | Kernel::Mdot => OutShape::Matrix(n, n),
            Kernel::Regressor | Kernel::RegressorSlotineLi | Kernel::RegressorPaper { .. } => {
                OutShape::Matrix(n, p)
            }
        }
    }

    /// Evaluates the kernel at one state `x` (one slice per [`Kernel::inputs`], each of
    /// length `model.dof()`) into `out`, with the workspace `data` and the regressor storage
    /// `y` (`n x p`), (the size of [`Kernel::out_shape`]). Fails only for
    /// forward dynamics with `M(q)` not positive definite.
    pub fn eval(
        self,
        model: &Model<f64>,
        data: &mut Data<f64>,
        y: &mut DMatrix<f64>,
        x: &[&[f64]],
        out: &mut [f64],
    ) -> Result<(), String> {
        match self {
            Kernel::Rnea => out.copy_from_slice(rnea(model, data, x[0], x[1], x[2])),
            Kernel::Gravity => out.copy_from_slice(gravity(model, data, x[0])),
            Kernel::ForwardDynamics => {
                let qdd = forward_dynamics(model, data, x[0], x[1], x[2])
                    .map_err(|e| format!("forward dynamics: {e}"))?;
                out.copy_from_slice(qdd);
            }
            Kernel::MassMatrix => row_major(crba(model, data, x[0]), out),
            Kernel::Coriolis => row_major(coriolis_matrix(model, data, x[0], x[1]), out),
            Kernel::Mdot => row_major(mass_matrix_derivative(model, data, x[0], x[1]), out),
            Kernel::Regressor => {
                regressor_standard(model, data, x[0], x[1], x[2], y);
                row_major(y, out);
            }
            Kernel::RegressorSlotineLi => {
                regressor_slotine_li(model, data, x[0], x[1], x[2], x[3], y);
                row_major(y, out);
            }
            Kernel::RegressorPaper { t11 } => {
                regressor_paper(model, data, x[0], x[1], x[2], x[3], t11, y);
                row_major(y, out);
            }
        }
        Ok(())
    }
}

/// The result shape of one state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutShape {
    /// A vector of this length.
    Vector(usize),
    /// A matrix (rows, columns).
    Matrix(usize, usize),
}

impl OutShape {
    /// Number of values.
    pub fn len(self) -> usize {
        match self {
            OutShape::Vector(n) => n,
            OutShape::Matrix(r, c) => r * c,
        }
    }
    /// Whether it holds no value.
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }
    /// The dimensions after `lead` (the batch size, if any), and their number.
    pub fn dims(self, lead: Option<usize>) -> ([usize; 3], usize) {
        let mut d = [0; 3];
        let mut k = 0;
        if let Some(l) = lead {
            d[0] = l;
            k = 1;
        }
        match self {
            OutShape::Vector(n) => {
                d[k] = n;
                (d, k + 1)
            }
            OutShape::Matrix(r, c) => {
                d[k] = r;
                d[k + 1] = c;
                (d, k + 2)
            }
        }
    }
}

/// Copies a column-major matrix into a row-major block.
fn row_major(m: &DMatrix<f64>, out: &mut [f64]) {
    let (r, c) = m.shape();
    let src = m.as_slice();
    for j in 0..c {
        let col = &src[j * r..(j + 1) * r];
        for i in 0..r {
            out[i * c + j] = col[i];
        }
    }
}
