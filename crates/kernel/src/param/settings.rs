//! [`Settings`]: a packing's parameters as a user gives them (a flag or a sweep key
//! each, any of them left out), and [`Settings::resolve`], the one place that turns them
//! into numbers ([`Resolved`]): defaults, "auto" (eq. 17 for `n`, the scene's `eta0`,
//! the iteration budget), the rules that `x1` goes with `gamma2` and `beta` with
//! `alpha`, and validation. `fbpack pack` and every grid point of a study call it.

use super::error::{check, check_seed, ParamError};
use super::table::{Param, Resolved, AUTO_N_MIN, DEFAULT_ETA0};
use super::value::Value;
use crate::scene::{auto_eta0, default_max_iter, min_n_eq17, Params, Scene};
use crate::species::Species;

/// A packing's parameters as given: each [`Param`] set to a value, to `"auto"`, or left
/// out (its default).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Settings {
    values: Vec<(Param, Value)>,
}

impl Settings {
    /// Nothing given: every parameter at its default.
    pub fn new() -> Settings {
        Settings::default()
    }

    /// Sets one parameter (replacing an earlier value).
    pub fn set(&mut self, p: Param, v: Value) -> &mut Settings {
        self.values.retain(|(q, _)| *q != p);
        self.values.push((p, v));
        self
    }

    /// [`Settings::set`], by value.
    pub fn with(mut self, p: Param, v: Value) -> Settings {
        self.set(p, v);
        self
    }

    /// The values given, in the order they were set.
    pub fn iter(&self) -> impl Iterator<Item = (Param, Value)> + '_ {
        self.values.iter().copied()
    }

    /// The value given for a parameter, if any (`Some(Value::Auto)` when "auto" was given).
    pub fn given(&self, p: Param) -> Option<Value> {
        self.values.iter().find(|(q, _)| *q == p).map(|(_, v)| *v)
    }

    /// The number given for a parameter, or its default number; `None` for "auto" and for
    /// an absent parameter without a numeric default.
    fn number(&self, p: Param) -> Option<f64> {
        match self.given(p) {
            Some(v) => v.number(),
            None => p.default_number(),
        }
    }

    /// Every parameter resolved to a number and validated: the job a study stores and
    /// the packing `fbpack pack` makes.
    ///
    /// - Absent parameters take their default (the table's `default`).
    /// - `x1` is meaningful only with `gamma2`.
    /// - `n = "auto"` is `max(2000, N_min)`, `N_min` the smallest N eq. (17) allows at the
    ///   given `eta0` (0.8 when `eta0` is auto too), stepped up until rounding `x1 N`
    ///   keeps eq. (17).
    /// - `eta0 = "auto"` is [`auto_eta0`] at that N; `max_iter = "auto"` is
    ///   [`default_max_iter`].
    pub fn resolve(&self) -> Result<Resolved, ParamError> {
        let r = self.resolve_numbers()?;
        r.scene()?;
        Ok(r)
    }

    /// [`Settings::resolve`] without the validation of the scene: the numbers the
    /// parameters resolve to (for a message about a refused one). Refuses only `x1`
    /// without `gamma2`.
    pub fn resolve_numbers(&self) -> Result<Resolved, ParamError> {
        let gamma2 = self.given(Param::Gamma2).and_then(Value::number);
        if gamma2.is_none() && self.given(Param::X1).is_some() {
            return Err(ParamError::Conflict {
                param: Param::X1,
                needs: Param::Gamma2,
                why: "x1 (the number fraction of species 1) is meaningful only with gamma2",
            });
        }
        let alpha = self.given(Param::Alpha).and_then(Value::number);
        if alpha.is_none() && self.given(Param::Beta).is_some() {
            return Err(ParamError::Conflict {
                param: Param::Beta,
                needs: Param::Alpha,
                why: "beta (the middle semi-axis alpha^beta of an ellipsoid) is meaningful \
                      only with alpha",
            });
        }
        let gamma1 = self.given(Param::Gamma1).and_then(Value::number);
        if alpha.is_some() && gamma1.is_some_and(|g| g != 0.0) {
            return Err(ParamError::Conflict {
                param: Param::Gamma1,
                needs: Param::Alpha,
                why: "species 1 is an ellipsoid when alpha is given: its gamma must be 0",
            });
        }
        let mut r = Resolved::from_fn(|p| self.number(p).map(|x| exact(p, x, self.given(p))));
        r.gamma2 = gamma2;
        r.x1 = gamma2.and(self.number(Param::X1));
        r.alpha = alpha;
        r.beta = alpha.and(self.number(Param::Beta));
        let eta0_given = self.given(Param::Eta0).and_then(Value::number);
        let n_auto = self.given(Param::N).and_then(Value::number).is_none();
        if n_auto {
            // the number fractions are what matter to eq. (17): take them at N = 2000
            let at_min = Resolved {
                n: AUTO_N_MIN,
                ..r.clone()
            };
            let eta = eta0_given.unwrap_or(DEFAULT_ETA0);
            let (_, min_n) = min_n_eq17(&at_min.species(), eta);
            r.n = (min_n as u64).max(AUTO_N_MIN);
        }
        r.eta0 = eta0_given.unwrap_or_else(|| auto_eta0(&r.species()));
        if self.given(Param::MaxIter).and_then(Value::number).is_none() {
            r.max_iter = default_max_iter(r.n_tau);
        }
        if n_auto {
            // rounding x1·N may shift the fractions a little: step N up until eq. (17) holds
            for _ in 0..64 {
                match r.params().validate() {
                    Err(ParamError::BoxTooSmall { .. }) => r.n += 1,
                    _ => break,
                }
            }
        }
        Ok(r)
    }
}

/// CGW'15's `(α, β)` of an ellipsoid with semi-axes in the ratios `s` (any order, any
/// scale): sorted and divided by the smallest they are `1 : b : c`, so `α = c` and
/// `β = ln b / ln c` (0 when `c = 1`). [`Params::from_resolved`] turns them back into
/// `1 : α^β : α`. Refuses a non-positive or non-finite ratio, naming `semi_axes`.
pub fn alpha_beta(s: [f64; 3]) -> Result<(f64, f64), ParamError> {
    let mut r = s;
    if let Some(&bad) = r.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        return Err(ParamError::Species {
            species: None,
            field: "semi_axes",
            value: bad,
            expected: "three finite ratios > 0",
        });
    }
    r.sort_by(f64::total_cmp);
    let (b, c) = (r[1] / r[0], r[2] / r[0]);
    let beta = if c > 1.0 {
        (b.ln() / c.ln()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Ok((c, beta))
}

/// A number as the parameter's kind: integers exactly (a seed near 2⁶³ does not survive
/// `f64`, so the given integer is kept).
fn exact(p: Param, x: f64, given: Option<Value>) -> Value {
    match (p.is_integer(), given) {
        (true, Some(Value::Int(n))) => Value::Int(n),
        (true, _) => Value::Int(x as u64),
        (false, _) => Value::Float(x),
    }
}

impl Resolved {
    /// The kernel parameters (not yet validated: [`Resolved::scene`] does that).
    pub fn params(&self) -> Params {
        Params::from_resolved(self)
    }

    /// The species of these parameters.
    pub fn species(&self) -> Vec<Species> {
        self.params().species
    }

    /// The validated scene, the seed checked too.
    pub fn scene(&self) -> Result<Scene, ParamError> {
        check_seed(self.seed)?;
        if let Some(a) = self.alpha {
            check(Param::Alpha, None, a)?;
        }
        if let Some(b) = self.beta {
            check(Param::Beta, None, b)?;
        }
        self.params().validate()
    }
}
