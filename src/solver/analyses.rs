//! The in-run analyses (`[[analysis]]`): the gauges each one reads, sampled after the step
//! that reaches each sampling time of its window, and the result computed on demand from
//! the samples so far (analysis::reflection). Every rank records the same samples (the
//! probes are collective), so the result does not depend on the decomposition.

use super::Solver;
use crate::analysis::reflection::{self, Separation};
use crate::analysis::waves;
use crate::error::{HouleError, Result};
use crate::scene::Scene;
use std::f64::consts::PI;

/// One analysis's record.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorder {
    /// Indices of its gauges among the probe columns, and their x.
    columns: Vec<usize>,
    x: Vec<f64>,
    k: f64,
    /// The next sampling time (s).
    pub next: f64,
    /// Sample times and, per gauge, the elevations.
    pub t: Vec<f64>,
    pub eta: Vec<Vec<f64>>,
}

/// The result of a reflection analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reflection {
    pub separation: Separation,
    /// The samples it used.
    pub samples: usize,
}

impl Recorder {
    /// The recorders of a scene's analyses; refuses gauges at the method's singular
    /// spacings for the wave's wavelength.
    pub fn of_scene(scene: &Scene) -> Result<Vec<Recorder>> {
        let columns = scene.probe_columns();
        let g = scene.gravity_norm();
        let depth = scene.wave_depth();
        scene
            .analysis
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let idx: Vec<usize> = a
                    .gauges
                    .iter()
                    .map(|g| {
                        columns
                            .iter()
                            .position(|c| &c.name == g)
                            .expect("validated")
                    })
                    .collect();
                let x: Vec<f64> = idx.iter().map(|&c| columns[c].point[0]).collect();
                let k = waves::wavenumber(2.0 * PI * a.frequency, depth, g);
                // an incident wave alone must be separable at these spacings
                let probe: Vec<_> = x
                    .iter()
                    .map(|&xi| nalgebra::Complex::new(0.0, -k * xi).exp())
                    .collect();
                reflection::separate(a.method, &probe, &x, k).map_err(|e| {
                    HouleError::Scene(format!(
                        "analysis[{i}] ({}): gauges {:?} at x = {x:?} m: {e}",
                        a.name, a.gauges
                    ))
                })?;
                Ok(Recorder {
                    eta: vec![Vec::new(); idx.len()],
                    columns: idx,
                    x,
                    k,
                    next: a.window[0],
                    t: Vec::new(),
                })
            })
            .collect()
    }

    /// The words a checkpoint keeps: next, n, the n times, then each gauge's n values.
    pub fn to_words(&self) -> Vec<f64> {
        let mut w = vec![self.next, self.t.len() as f64];
        w.extend(&self.t);
        for e in &self.eta {
            w.extend(e);
        }
        w
    }

    /// Restores `to_words` from the front of `words`; returns the words it took.
    pub fn restore(&mut self, words: &[f64]) -> std::result::Result<usize, String> {
        let short = || "the analyses' block is shorter than its samples".to_string();
        let (&next, &n) = (
            words.first().ok_or_else(short)?,
            words.get(1).ok_or_else(short)?,
        );
        if !(n >= 0.0 && n.fract() == 0.0 && n <= crate::scene::MAX_ANALYSIS_SAMPLES) {
            return Err(format!("an analysis with {n} samples"));
        }
        let n = n as usize;
        let need = 2 + n * (1 + self.eta.len());
        if words.len() < need {
            return Err(short());
        }
        self.next = next;
        self.t = words[2..2 + n].to_vec();
        for (g, e) in self.eta.iter_mut().enumerate() {
            *e = words[2 + n * (1 + g)..2 + n * (2 + g)].to_vec();
        }
        Ok(need)
    }
}

impl<const D: usize> Solver<D> {
    /// After a step: samples the gauges of every analysis whose next sampling time the
    /// step reached (collective).
    pub(super) fn record_analyses(&mut self) {
        let t = self.time;
        let due = self
            .scene
            .analysis
            .iter()
            .zip(&self.recorders)
            .any(|(a, r)| t >= r.next && t <= a.window[1] + 1e-9 * a.window[1]);
        if !due {
            return;
        }
        let values = self.probe_values();
        for (a, r) in self.scene.analysis.iter().zip(self.recorders.iter_mut()) {
            if t >= r.next && t <= a.window[1] + 1e-9 * a.window[1] {
                r.t.push(t);
                for (e, &c) in r.eta.iter_mut().zip(&r.columns) {
                    e.push(values[c]);
                }
                let dt = a.interval();
                // the first sampling time after t
                let k = ((t - a.window[0]) / dt).floor() + 1.0;
                r.next = a.window[0] + k * dt;
            }
        }
    }

    /// The reflection analysis `name` from its samples so far.
    pub fn reflection(&self, name: &str) -> Result<Reflection> {
        let Some(i) = self.scene.analysis.iter().position(|a| a.name == name) else {
            let names: Vec<&str> = self
                .scene
                .analysis
                .iter()
                .map(|a| a.name.as_str())
                .collect();
            return Err(HouleError::InvalidArgument(format!(
                "no analysis {name:?} in the scene (its [[analysis]]: {names:?})"
            )));
        };
        let (a, r) = (&self.scene.analysis[i], &self.recorders[i]);
        let omega = 2.0 * PI * a.frequency;
        // n samples Δ apart stand for n Δ of record
        let covered = r.t.last().map_or(0.0, |l| l - r.t[0] + a.interval());
        if r.t.len() < 3 || covered < 1.0 / a.frequency {
            return Err(HouleError::InvalidArgument(format!(
                "analysis {name:?}: {} samples over {covered:.4} s of its window {:?} at t = {} \
                 s; it needs at least one period ({:.4} s)",
                r.t.len(),
                a.window,
                self.time,
                1.0 / a.frequency
            )));
        }
        let amp: Vec<_> = r
            .eta
            .iter()
            .map(|e| reflection::harmonic(&r.t, e, omega))
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| HouleError::InvalidArgument(format!("analysis {name:?}: {e}")))?;
        let separation = reflection::separate(a.method, &amp, &r.x, r.k)
            .map_err(|e| HouleError::InvalidArgument(format!("analysis {name:?}: {e}")))?;
        Ok(Reflection {
            separation,
            samples: r.t.len(),
        })
    }
}
