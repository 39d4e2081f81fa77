//! Array arguments and results.
//!
//! An argument that is a numpy float64 array (aligned, native byte order, any strides: C or
//! Fortran order, or a strided view) is read in place, without a copy; anything else (other
//! dtypes, lists, scalars) is converted once by numpy (`asarray(x, dtype=float64)`).
//! Results are new C-ordered float64 arrays.
//!
//! Reads happen either with the GIL held (single states: nothing else can run, and this
//! crate never writes into a caller's array), or with the GIL released under a numpy
//! read-only borrow held for the whole call (batches, see [`crate::batch`]).

use numpy::PyArrayDescrMethods;
use numpy::npyffi::NPY_TYPES;
use numpy::{
    AllowTypeChange, PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayLikeDyn, PyArrayMethods,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use std::os::raw::c_int;

use crate::errors::model_err;

/// An argument as Python passes it: an array, or anything numpy converts to one.
pub type In<'py> = Bound<'py, PyAny>;

/// A float64 array argument.
pub struct Arg<'py> {
    /// The argument's name in messages (`q`, `qd`, `Q`, ...).
    pub name: &'static str,
    arr: Bound<'py, PyArrayDyn<f64>>,
}

impl<'py> Arg<'py> {
    /// Reads `obj`: a float64 ndarray as it is, anything else converted by numpy. The error
    /// is the reason, for the caller's exception.
    pub fn extract(obj: &Bound<'py, PyAny>, name: &'static str) -> Result<Self, String> {
        // The common case first: an aligned float64 array in native byte order (checked on
        // the descriptor's type number, cheaper than numpy's dtype equivalence).
        if let Ok(u) = obj.cast::<PyUntypedArray>() {
            let d = u.dtype();
            if d.num() == NPY_TYPES::NPY_DOUBLE as c_int
                && d.is_native_byteorder() != Some(false)
                && u.is_aligned()
            {
                // SAFETY: an ndarray of float64 elements is a `PyArrayDyn<f64>`.
                let arr = unsafe { u.cast_unchecked::<PyArrayDyn<f64>>() }.clone();
                return Ok(Arg { name, arr });
            }
        }
        if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
            // An unaligned buffer: numpy copies it into an aligned array.
            let copy = a
                .cast_array::<f64>(false)
                .map_err(|e| format!("{name}: {e}"))?;
            return Ok(Arg { name, arr: copy });
        }
        let converted = obj
            .extract::<PyArrayLikeDyn<'py, f64, AllowTypeChange>>()
            .map_err(|e| {
                let kind = obj
                    .get_type()
                    .name()
                    .map(|s| s.to_string())
                    .unwrap_or_else(|_| "?".into());
                format!("{name}: expected an array of numbers, got {kind} ({e})")
            })?;
        let arr: Bound<'py, PyArrayDyn<f64>> = (**converted).clone();
        drop(converted);
        Ok(Arg { name, arr })
    }

    /// The array's shape.
    pub fn shape(&self) -> &[usize] {
        self.arr.shape()
    }

    /// Number of dimensions.
    pub fn ndim(&self) -> usize {
        self.arr.ndim()
    }

    /// The underlying array (to take a read-only borrow for a batch).
    pub fn array(&self) -> &Bound<'py, PyArrayDyn<f64>> {
        &self.arr
    }

    /// Raw view of the data (valid while `self` lives and nothing writes to the array).
    pub fn raw(&self) -> Raw {
        let shape = self.arr.shape();
        let strides = self.arr.strides();
        let mut r = Raw {
            ptr: self.arr.data() as *const f64,
            ndim: shape.len(),
            shape: [1; 3],
            strides: [0; 3],
        };
        for (k, (&s, &st)) in shape.iter().zip(strides).enumerate().take(3) {
            r.shape[k] = s;
            // Aligned float64 arrays have strides that are multiples of 8 bytes.
            r.strides[k] = st / std::mem::size_of::<f64>() as isize;
        }
        r
    }

    /// The values of a 1-D argument of length `n` (in place when contiguous, else gathered
    /// into `scratch`), checked finite. GIL held.
    pub fn vector<'a>(&'a self, n: usize, scratch: &'a mut [f64]) -> Result<&'a [f64], String> {
        let shape = self.shape();
        if shape.len() != 1 || shape[0] != n {
            return Err(format!(
                "{} has shape {}, expected ({n},)",
                self.name,
                shape_text(shape)
            ));
        }
        // SAFETY: the GIL is held for the lifetime of the returned slice (it borrows
        // `self`, which holds a `Bound`), so no Python code runs meanwhile, and no Rust
        // code of this crate writes to an argument's array.
        let v = unsafe { self.raw().row(0, scratch) };
        check_finite(self.name, v, None)?;
        Ok(v)
    }

    /// A float scalar from a 0-d array.
    pub fn scalar(&self) -> Option<f64> {
        if self.ndim() == 0 {
            // SAFETY: GIL held; a 0-d array holds one element at `data`.
            Some(unsafe { *self.arr.data() })
        } else {
            None
        }
    }
}

/// A raw view of up to 3 dimensions (strides in elements), `Send` so that a batch can read
/// it with the GIL released while the owner keeps the array alive and borrowed.
#[derive(Clone, Copy, Debug)]
pub struct Raw {
    ptr: *const f64,
    /// Number of dimensions.
    pub ndim: usize,
    /// Sizes (1 beyond `ndim`).
    pub shape: [usize; 3],
    /// Strides in elements.
    pub strides: [isize; 3],
}

// SAFETY: a `Raw` is only read, while its array is kept alive (a `Bound` held by the
// caller) and read-only borrowed (numpy's borrow checking) for the whole batch.
unsafe impl Send for Raw {}
// SAFETY: as above; concurrent reads of immutable data.
unsafe impl Sync for Raw {}

impl Raw {
    /// Row `i` of a 2-D view (the whole vector of a 1-D view for `i = 0`): in place when its
    /// elements are contiguous, else gathered into `scratch`.
    ///
    /// # Safety
    /// The array must be alive and not written to while the slice is used, and `i` must be
    /// a valid row (`i < shape[0]` for 2-D, `i = 0` for 1-D).
    pub unsafe fn row<'a>(&self, i: usize, scratch: &'a mut [f64]) -> &'a [f64] {
        let (len, step, start) = if self.ndim == 1 {
            (self.shape[0], self.strides[0], 0isize)
        } else {
            (self.shape[1], self.strides[1], i as isize * self.strides[0])
        };
        // SAFETY: by the caller's contract the offsets lie inside the array.
        unsafe {
            let base = self.ptr.offset(start);
            if step == 1 || len <= 1 {
                return std::slice::from_raw_parts(base, len);
            }
            for (k, out) in scratch[..len].iter_mut().enumerate() {
                *out = *base.offset(k as isize * step);
            }
        }
        &scratch[..len]
    }

    /// Element `(i, j)` of a 2-D view.
    ///
    /// # Safety
    /// As [`Raw::row`], with `j < shape[1]`.
    pub unsafe fn at(&self, i: usize, j: usize) -> f64 {
        // SAFETY: by the caller's contract.
        unsafe {
            *self
                .ptr
                .offset(i as isize * self.strides[0] + j as isize * self.strides[1])
        }
    }
}

/// `(7,)`, `(100, 7)`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [a] => format!("({a},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Every value finite, else `name[i] = v is not finite` (with the state index of a batch).
pub fn check_finite(name: &str, v: &[f64], state: Option<usize>) -> Result<(), String> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(match state {
            None => format!("{name}[{i}] = {} is not finite", v[i]),
            Some(k) => format!("{name}[{k}, {i}] = {} is not finite", v[i]),
        }),
    }
}

/// The argument `obj` called `name` as a new vector of `n` finite values (a `ModelError`
/// naming the argument and its shape otherwise): the one reader of 1-D arguments that are
/// kept (parameters, estimates, gravity).
pub fn vector_arg(obj: &Bound<'_, PyAny>, name: &'static str, n: usize) -> PyResult<Vec<f64>> {
    let a = Arg::extract(obj, name).map_err(model_err)?;
    let mut s = vec![0.0; n];
    let v = a.vector(n, &mut s).map_err(model_err)?;
    Ok(v.to_vec())
}

/// A new 1-D array holding `v`.
pub fn vector_out<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A new C-ordered float64 array of shape `dims` (1 to 3 dimensions), uninitialized:
/// the caller fills it completely (with [`data_mut`]) before Python sees it.
pub fn array_out<'py>(py: Python<'py>, dims: &[usize]) -> Bound<'py, PyUntypedArray> {
    // SAFETY: the callers write every element before the array is returned to Python
    // (every kernel writes its whole output block; on an error the array is dropped).
    unsafe {
        match *dims {
            [a] => PyArray1::<f64>::new(py, [a], false).as_untyped().clone(),
            [a, b] => PyArray2::<f64>::new(py, [a, b], false).as_untyped().clone(),
            [a, b, c] => PyArray3::<f64>::new(py, [a, b, c], false)
                .as_untyped()
                .clone(),
            _ => PyArrayDyn::<f64>::new(py, dims, false).as_untyped().clone(),
        }
    }
}

/// The data of an array made by [`array_out`].
///
/// # Safety
/// `arr` must come from [`array_out`] and no one else may reference it yet.
// A new array is written through a shared `Bound` (numpy's own API does the same); the
// caller guarantees nothing else can see it.
#[allow(clippy::mut_from_ref)]
pub unsafe fn data_mut<'a>(arr: &'a Bound<'_, PyUntypedArray>) -> &'a mut [f64] {
    let len: usize = arr.shape().iter().product();
    // SAFETY: by the caller's contract the array is a new, contiguous float64 array of
    // `len` elements that nothing else references.
    unsafe {
        let data = (*arr.as_array_ptr()).fields.data as *mut f64;
        if len == 0 {
            return &mut [];
        }
        std::slice::from_raw_parts_mut(data, len)
    }
}
