//! Input-output surfaces: one output over a 2-D grid of two inputs (the 3-D plots of
//! figures 7.8, 7.14, 7.18) or a 1-D sweep of one input (figures 6.7, 6.10).

use crate::error::{EvalError, quoted_list};
use crate::set::grid_point;
use crate::system::{Centroid, System};

/// One output over a grid of two inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// Values of the x input (columns).
    pub x: Vec<f64>,
    /// Values of the y input (rows).
    pub y: Vec<f64>,
    /// Row-major values: `values[iy * x.len() + ix]`; `None` where no rule fired.
    pub values: Vec<Option<Centroid>>,
}

impl Surface {
    /// The value at column `ix`, row `iy`.
    ///
    /// # Panics
    /// If an index is out of range.
    pub fn get(&self, ix: usize, iy: usize) -> Option<Centroid> {
        assert!(
            ix < self.x.len() && iy < self.y.len(),
            "surface index out of range"
        );
        self.values[iy * self.x.len() + ix]
    }
}

/// One output over a sweep of one input.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Values of the swept input.
    pub x: Vec<f64>,
    /// The output at each; `None` where no rule fired.
    pub values: Vec<Option<Centroid>>,
}

impl System {
    fn index_of(&self, name: &str) -> Result<usize, EvalError> {
        self.input_index(name)
            .ok_or_else(|| EvalError::UnknownInput {
                name: name.to_string(),
                known: quoted_list(self.inputs().iter().map(|v| v.name())),
            })
    }

    fn output_of(&self, name: &str) -> Result<usize, EvalError> {
        self.output_index(name)
            .ok_or_else(|| EvalError::UnknownOutput {
                name: name.to_string(),
                known: quoted_list(self.outputs().iter().map(|v| v.name())),
            })
    }

    /// The midpoint of every input's domain: the default for inputs a surface does not vary.
    pub fn domain_midpoints(&self) -> Vec<f64> {
        self.inputs()
            .iter()
            .map(|v| 0.5 * (v.domain()[0] + v.domain()[1]))
            .collect()
    }

    /// Evaluates `output` over `steps` x `steps` evenly spaced values of inputs `x` and `y`
    /// across their domains; other inputs take the values in `base` (input order; `None`
    /// means the domain midpoints).
    ///
    /// # Errors
    /// Unknown names, a `base` of the wrong length or with non-finite values.
    ///
    /// ```
    /// let system = it2fuzzy::studies::case_study_1()?;
    /// let s = system.surface("score", "distance", "cpa", 5, None)?;
    /// // Short distance and adequate CPA (2 m) score best.
    /// let best = s.get(0, 2).unwrap().crisp;
    /// assert!(s.values.iter().flatten().all(|c| c.crisp <= best + 1e-12));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn surface(
        &self,
        output: &str,
        x: &str,
        y: &str,
        steps: usize,
        base: Option<&[f64]>,
    ) -> Result<Surface, EvalError> {
        let (oi, xi, yi) = (
            self.output_of(output)?,
            self.index_of(x)?,
            self.index_of(y)?,
        );
        let mut inputs = base.map_or_else(|| self.domain_midpoints(), <[f64]>::to_vec);
        let steps = steps.max(2);
        let [xlo, xhi] = self.inputs()[xi].domain();
        let [ylo, yhi] = self.inputs()[yi].domain();
        let xs: Vec<f64> = (0..steps).map(|i| grid_point(xlo, xhi, steps, i)).collect();
        let ys: Vec<f64> = (0..steps).map(|i| grid_point(ylo, yhi, steps, i)).collect();
        let mut scratch = self.scratch();
        let mut values = Vec::with_capacity(steps * steps);
        for &yv in &ys {
            for &xv in &xs {
                inputs[xi] = xv;
                inputs[yi] = yv;
                values.push(self.evaluate_into(&inputs, &mut scratch)?.outputs()[oi]);
            }
        }
        Ok(Surface {
            x: xs,
            y: ys,
            values,
        })
    }

    /// Evaluates `output` at `steps` evenly spaced values of input `x` across its domain;
    /// other inputs as in [`System::surface`].
    ///
    /// # Errors
    /// As [`System::surface`].
    pub fn sweep(
        &self,
        output: &str,
        x: &str,
        steps: usize,
        base: Option<&[f64]>,
    ) -> Result<Sweep, EvalError> {
        let (oi, xi) = (self.output_of(output)?, self.index_of(x)?);
        let mut inputs = base.map_or_else(|| self.domain_midpoints(), <[f64]>::to_vec);
        let steps = steps.max(2);
        let [lo, hi] = self.inputs()[xi].domain();
        let xs: Vec<f64> = (0..steps).map(|i| grid_point(lo, hi, steps, i)).collect();
        let mut scratch = self.scratch();
        let mut values = Vec::with_capacity(steps);
        for &v in &xs {
            inputs[xi] = v;
            values.push(self.evaluate_into(&inputs, &mut scratch)?.outputs()[oi]);
        }
        Ok(Sweep { x: xs, values })
    }
}
