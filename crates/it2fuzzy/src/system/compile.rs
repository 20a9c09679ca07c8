//! The build step: checks a system's parts and compiles them into the index tables that
//! evaluation reads. Runs once per [`System`]; nothing here is on the evaluation path.
//!
//! The checks run in a fixed order (parts, variables, input weights, exact-reducer shapes,
//! then rule by rule) and stop at the first problem, so the error a system reports does not
//! depend on how the steps are split.

use std::sync::Arc;

use super::{CCons, CRule, CTerm, Pieces, System};
use crate::error::{Error, quoted_list};
use crate::ops::{Aggregation, Antecedent, Implication, Options, TypeReduction};
use crate::rule::{Connective, Rule};
use crate::set::{It2Set, grid_point};
use crate::variable::Variable;

impl System {
    /// Validates the parts and builds the evaluation tables.
    pub(super) fn compile(
        name: String,
        options: Options,
        inputs: Vec<Variable>,
        outputs: Vec<Variable>,
        rules: Vec<Rule>,
    ) -> Result<System, Error> {
        check_parts(&options, &inputs, &outputs, &rules)?;
        check_variables(&inputs, &outputs)?;
        if options.antecedent == Antecedent::WeightedSum {
            check_input_weights(&inputs)?;
        }
        if options.type_reduction == TypeReduction::Exact {
            check_piecewise_outputs(&outputs)?;
        }
        let set_start = set_offsets(&inputs);
        let out = OutputTables::sample(&outputs, options.points);
        let rt = RuleTables::resolve(
            &rules,
            &inputs,
            &outputs,
            &set_start,
            &out.cons_start,
            options.antecedent,
        )?;
        // Max aggregation (any implication) and bounded sum with product implication reduce
        // to one contribution per consequent: max_r min(f_r, mu) = min(max_r f_r, mu),
        // max_r f_r mu = (max_r f_r) mu, sum_r f_r mu = (sum_r f_r) mu.
        let per_rule = options.aggregation == Aggregation::BoundedSum
            && options.implication == Implication::Min;
        let names: Arc<[String]> = outputs.iter().map(|o| o.name().to_string()).collect();
        Ok(System {
            name,
            options,
            inputs,
            outputs,
            rules,
            names,
            set_start,
            terms: rt.terms,
            crules: rt.crules,
            rule_cons: rt.rule_cons,
            cons: out.cons,
            grids: out.grids,
            samples_lower: out.samples_lower,
            samples_upper: out.samples_upper,
            per_rule,
        })
    }
}

/// Every part is present and the output grid size is in range.
fn check_parts(
    options: &Options,
    inputs: &[Variable],
    outputs: &[Variable],
    rules: &[Rule],
) -> Result<(), Error> {
    if inputs.is_empty() {
        return Err(Error::Empty { what: "inputs" });
    }
    if outputs.is_empty() {
        return Err(Error::Empty { what: "outputs" });
    }
    if rules.is_empty() {
        return Err(Error::Empty { what: "rules" });
    }
    if !(2..=1_000_000).contains(&options.points) {
        return Err(Error::InvalidPoints {
            points: options.points,
        });
    }
    Ok(())
}

/// Variable names are unique across inputs and outputs, and every variable has a set.
fn check_variables(inputs: &[Variable], outputs: &[Variable]) -> Result<(), Error> {
    let mut seen: Vec<&str> = Vec::new();
    for (kind, v) in inputs
        .iter()
        .map(|v| ("input", v))
        .chain(outputs.iter().map(|v| ("output", v)))
    {
        if seen.contains(&v.name()) {
            return Err(Error::DuplicateName {
                kind,
                name: v.name().to_string(),
            });
        }
        seen.push(v.name());
        if v.sets().is_empty() {
            return Err(Error::NoSets {
                variable: v.name().to_string(),
            });
        }
    }
    Ok(())
}

/// For the weighted-sum antecedent: every input has a weight in [0, 1], summing to 1.
fn check_input_weights(inputs: &[Variable]) -> Result<(), Error> {
    let mut sum = 0.0;
    for v in inputs {
        match v.weight() {
            Some(w) if (0.0..=1.0).contains(&w) => sum += w,
            w => {
                return Err(Error::InvalidInputWeight {
                    variable: v.name().to_string(),
                    weight: w,
                });
            }
        }
    }
    if (sum - 1.0).abs() > 1e-9 {
        return Err(Error::InputWeightsSum { sum });
    }
    Ok(())
}

/// For the exact reducer: every output MF is piecewise linear.
fn check_piecewise_outputs(outputs: &[Variable]) -> Result<(), Error> {
    for o in outputs {
        for s in o.sets() {
            for mf in [s.upper(), s.lower()] {
                if !mf.is_piecewise_linear() {
                    return Err(Error::ExactNeedsPiecewiseLinear {
                        output: o.name().to_string(),
                        set: s.name().to_string(),
                        shape: mf.shape_name(),
                    });
                }
            }
        }
    }
    Ok(())
}

/// Where each input's sets start in the flat membership table; one more entry gives the
/// total.
fn set_offsets(inputs: &[Variable]) -> Vec<usize> {
    let mut set_start = Vec::with_capacity(inputs.len() + 1);
    let mut total = 0;
    for v in inputs {
        set_start.push(total);
        total += v.sets().len();
    }
    set_start.push(total);
    set_start
}

/// The output side of the tables: one consequent per output set, in output order.
struct OutputTables {
    /// Where each output's consequents start in `cons`; one more entry gives the total.
    cons_start: Vec<usize>,
    cons: Vec<CCons>,
    /// Each output's domain sampled at `points` points.
    grids: Vec<Vec<f64>>,
    /// Lower and upper membership of each consequent at its output's grid points,
    /// consequent after consequent.
    samples_lower: Vec<f64>,
    samples_upper: Vec<f64>,
}

impl OutputTables {
    /// Samples every output set on its output's grid of `n` points.
    fn sample(outputs: &[Variable], n: usize) -> OutputTables {
        let mut t = OutputTables {
            cons_start: Vec::with_capacity(outputs.len() + 1),
            cons: Vec::new(),
            grids: Vec::with_capacity(outputs.len()),
            samples_lower: Vec::new(),
            samples_upper: Vec::new(),
        };
        for (oi, o) in outputs.iter().enumerate() {
            t.cons_start.push(t.cons.len());
            let [lo, hi] = o.domain();
            let grid: Vec<f64> = (0..n).map(|i| grid_point(lo, hi, n, i)).collect();
            for (si, s) in o.sets().iter().enumerate() {
                let base = t.samples_upper.len();
                for &x in &grid {
                    let m = s.membership(x);
                    t.samples_lower.push(m.lower);
                    t.samples_upper.push(m.upper);
                }
                let ups = &t.samples_upper[base..];
                let first = ups.iter().position(|&u| u > 0.0).unwrap_or(n);
                let last = ups.iter().rposition(|&u| u > 0.0).unwrap_or(0);
                t.cons.push(consequent(oi, si, s, [lo, hi], first, last));
            }
            t.grids.push(grid);
        }
        t.cons_start.push(t.cons.len());
        t
    }
}

/// The consequent of set `si` of output `oi`, whose samples are positive from grid index
/// `first` to `last`.
fn consequent(
    oi: usize,
    si: usize,
    s: &It2Set,
    [lo, hi]: [f64; 2],
    first: usize,
    last: usize,
) -> CCons {
    let pieces: Option<(Pieces, Pieces)> = match (
        s.lower().linear_pieces(lo, hi),
        s.upper().linear_pieces(lo, hi),
    ) {
        (Some(l), Some(u)) => Some((l, u)),
        _ => None,
    };
    let nonzero = pieces
        .as_ref()
        .map_or([(f64::NEG_INFINITY, f64::INFINITY); 2], |(l, u)| {
            [nonzero_span(l), nonzero_span(u)]
        });
    CCons {
        output: oi,
        set: si,
        first,
        last,
        pieces,
        nonzero,
    }
}

/// The span outside which a piecewise-linear function is zero.
fn nonzero_span(p: &[(f64, f64)]) -> (f64, f64) {
    let (Some(i), Some(j)) = (
        p.iter().position(|q| q.1 > 0.0),
        p.iter().rposition(|q| q.1 > 0.0),
    ) else {
        return (f64::INFINITY, f64::NEG_INFINITY);
    };
    (p[i.saturating_sub(1)].0, p[(j + 1).min(p.len() - 1)].0)
}

/// The rule side of the tables: rules with their names resolved to indices.
struct RuleTables {
    /// Antecedent terms, rule after rule.
    terms: Vec<CTerm>,
    crules: Vec<CRule>,
    /// Consequent indices, rule after rule.
    rule_cons: Vec<u32>,
}

impl RuleTables {
    /// Checks every rule and resolves its variable and set names, rule by rule.
    fn resolve(
        rules: &[Rule],
        inputs: &[Variable],
        outputs: &[Variable],
        set_start: &[usize],
        cons_start: &[usize],
        antecedent: Antecedent,
    ) -> Result<RuleTables, Error> {
        let mut t = RuleTables {
            terms: Vec::new(),
            crules: Vec::with_capacity(rules.len()),
            rule_cons: Vec::new(),
        };
        for (ri, r) in rules.iter().enumerate() {
            let rule = ri + 1;
            check_rule(rule, r)?;
            let t0 = t.terms.len();
            t.resolve_antecedents(rule, r, inputs, set_start)?;
            if antecedent == Antecedent::WeightedSum {
                renormalise_weights(&mut t.terms[t0..]);
            }
            let c0 = t.rule_cons.len();
            t.resolve_consequents(rule, r, outputs, cons_start)?;
            t.crules.push(CRule {
                terms: (t0 as u32, t.terms.len() as u32),
                cons: (c0 as u32, t.rule_cons.len() as u32),
                or: r.connective == Connective::Or,
                weight: r.weight,
            });
        }
        Ok(t)
    }

    /// Appends the terms of rule number `rule` (1-based, for errors).
    fn resolve_antecedents(
        &mut self,
        rule: usize,
        r: &Rule,
        inputs: &[Variable],
        set_start: &[usize],
    ) -> Result<(), Error> {
        let mut used: Vec<usize> = Vec::new();
        for t in &r.antecedents {
            let vi = inputs
                .iter()
                .position(|v| v.name() == t.variable)
                .ok_or_else(|| Error::UnknownVariable {
                    rule,
                    kind: "input",
                    name: t.variable.clone(),
                    known: quoted_list(inputs.iter().map(Variable::name)),
                })?;
            if used.contains(&vi) {
                return Err(Error::RepeatedVariable {
                    rule,
                    variable: t.variable.clone(),
                });
            }
            used.push(vi);
            let v = &inputs[vi];
            let si = v.set_index(&t.set).ok_or_else(|| Error::UnknownSet {
                rule,
                variable: t.variable.clone(),
                set: t.set.clone(),
                known: quoted_list(v.sets().iter().map(|s| s.name())),
            })?;
            self.terms.push(CTerm {
                set: (set_start[vi] + si) as u32,
                negated: t.negated,
                weight: v.weight().unwrap_or(0.0),
            });
        }
        Ok(())
    }

    /// Appends the consequents of rule number `rule` (1-based, for errors).
    fn resolve_consequents(
        &mut self,
        rule: usize,
        r: &Rule,
        outputs: &[Variable],
        cons_start: &[usize],
    ) -> Result<(), Error> {
        let mut used: Vec<usize> = Vec::new();
        for (oname, sname) in &r.consequents {
            let oi = outputs
                .iter()
                .position(|v| v.name() == oname)
                .ok_or_else(|| Error::UnknownVariable {
                    rule,
                    kind: "output",
                    name: oname.clone(),
                    known: quoted_list(outputs.iter().map(Variable::name)),
                })?;
            if used.contains(&oi) {
                return Err(Error::RepeatedVariable {
                    rule,
                    variable: oname.clone(),
                });
            }
            used.push(oi);
            let o = &outputs[oi];
            let si = o.set_index(sname).ok_or_else(|| Error::UnknownSet {
                rule,
                variable: oname.clone(),
                set: sname.clone(),
                known: quoted_list(o.sets().iter().map(|s| s.name())),
            })?;
            self.rule_cons.push((cons_start[oi] + si) as u32);
        }
        Ok(())
    }
}

/// A rule has both parts and a weight in [0, 1].
fn check_rule(rule: usize, r: &Rule) -> Result<(), Error> {
    if r.antecedents.is_empty() {
        return Err(Error::EmptyRulePart { rule, part: "if" });
    }
    if r.consequents.is_empty() {
        return Err(Error::EmptyRulePart { rule, part: "then" });
    }
    if !(r.weight.is_finite() && (0.0..=1.0).contains(&r.weight)) {
        return Err(Error::InvalidRuleWeight {
            rule,
            weight: r.weight,
        });
    }
    Ok(())
}

/// Renormalises a rule's input weights over the inputs it names; all-zero weights share
/// equally.
fn renormalise_weights(terms: &mut [CTerm]) {
    let sum: f64 = terms.iter().map(|t| t.weight).sum();
    let k = terms.len() as f64;
    for t in terms {
        t.weight = if sum > 0.0 { t.weight / sum } else { 1.0 / k };
    }
}
