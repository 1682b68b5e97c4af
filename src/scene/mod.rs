//! The scene: what is modelled, as plain data read from TOML and validated.
//!
//! Every key is documented in docs/SCENE.md. Unknown keys are errors, and validation names
//! the offending key and value, so a typo cannot silently change the physics.

use crate::error::{HouleError, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

mod diffusion;
mod plates;
mod presets;
mod probes;
mod tank;
mod validate;
mod viscosity;
mod wave_channel;
pub use diffusion::DensityDiffusion;
pub use plates::PlateSpec;
pub use presets::{Preset, PresetValues};
pub use probes::{GaugeX, MAX_GAUGES, ProbeColumn, ProbeKind, ProbeSpec};
pub use tank::{Axis, Tank, WallCondition, WallConditions, WallName};
pub use viscosity::Viscosity;
pub use wave_channel::{
    AnalysisKind, AnalysisSpec, Correction, DampingSpec, MAX_ANALYSIS_SAMPLES, MotionKind,
    Spectrum, WavemakerSpec,
};

/// A whole scene file.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Number of space dimensions, 2 or 3.
    pub dim: usize,
    /// Physical time (s) at which the runner stops.
    pub end_time: f64,
    pub fluid: Fluid,
    pub numerics: Numerics,
    pub tank: Tank,
    #[serde(default)]
    pub fluid_box: Vec<FluidBox>,
    #[serde(default)]
    pub probe: Vec<ProbeSpec>,
    /// Rigid plates in the flow (`[[plate]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub plate: Vec<PlateSpec>,
    #[serde(default)]
    pub output: Output,
    #[serde(default)]
    pub parallel: Parallel,
    /// The piston wavemaker at the tank's left end (at most one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wavemaker: Option<WavemakerSpec>,
    /// The absorbing zone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<DampingSpec>,
    /// Analyses computed in the run (`kind = "reflection"`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub analysis: Vec<AnalysisSpec>,
}

/// Properties of the liquid and of the weakly-compressible model.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    #[serde(default = "default_rest_density")]
    pub rest_density: f64,
    /// Gravity vector (m/s²), `dim` components.
    pub gravity: Vec<f64>,
    /// Added to gravity in the momentum equation (m/s², `dim` components), e.g. the
    /// pressure gradient that drives a periodic channel flow.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_force: Option<Vec<f64>>,
    /// c0 (m/s) given directly (flows without gravity or depth); otherwise
    /// c0 = sound_speed_factor * sqrt(2 |g| reference_depth).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sound_speed: Option<f64>,
    #[serde(default = "default_sound_speed_factor")]
    pub sound_speed_factor: f64,
    /// Depth (m) that sets the speed of sound (required without `sound_speed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_depth: Option<f64>,
    /// Added to the equation of state's pressure (Pa): a positive background pressure keeps
    /// the pressure positive in confined flows (no tensile instability); not for free
    /// surfaces.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub background_pressure: Option<f64>,
    /// Tait exponent gamma.
    #[serde(default = "default_gamma")]
    pub eos_exponent: f64,
    /// Start each fluid box in hydrostatic equilibrium (pressure from the top of its box).
    #[serde(default = "default_true")]
    pub hydrostatic_init: bool,
}

/// Kernel families.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum KernelKind {
    /// The seed's Gaussian, truncated at 3h and shifted to reach zero there.
    Gaussian,
    /// Wendland C2 (support 2h).
    Wendland,
    /// Monaghan & Lattanzio cubic spline (support 2h).
    Cubic,
}

/// Time integrators.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// Midpoint Runge–Kutta of order 2 (the seed's), 2 force evaluations per step.
    Rk2,
    /// Classical Runge–Kutta of order 4, 4 evaluations per step.
    Rk4,
    /// Symplectic position-Verlet predictor–corrector, 2 evaluations per step.
    Symplectic,
    /// Verlet with a corrective Euler step every `verlet_correction_interval` steps, 1 evaluation per step.
    Verlet,
}

/// How a mirror ghost's pressure is set.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum GhostPressure {
    /// The source particle's pressure (the seed's choice).
    Mirror,
    /// The source particle's pressure plus the hydrostatic difference rho g . (x_ghost - x_source).
    Hydrostatic,
}

/// Discretisation and numerical options.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Initial particle spacing (m).
    pub dx: f64,
    #[serde(default = "default_kernel")]
    pub kernel: KernelKind,
    #[serde(default = "default_h_over_dx")]
    pub h_over_dx: f64,
    #[serde(default = "default_integrator")]
    pub integrator: IntegratorKind,
    /// Acoustic Courant number: dt <= cfl * h / (c0 + max |u|).
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    #[serde(default = "default_viscosity")]
    pub viscosity: Viscosity,
    #[serde(default = "default_diffusion")]
    pub density_diffusion: DensityDiffusion,
    #[serde(default = "default_ghost_pressure")]
    pub ghost_pressure: GhostPressure,
    /// Steps between the corrective Euler steps of the Verlet integrator.
    #[serde(default = "default_verlet_interval")]
    pub verlet_correction_interval: u32,
    /// Steps between reorderings of the particle arrays by cell (memory locality).
    #[serde(default = "default_reorder_interval")]
    pub reorder_interval: u32,
    /// The step fails when some particle has |rho/rho0 - 1| above this.
    #[serde(default = "default_density_limit")]
    pub density_drift_limit: f64,
    /// Particle shifting (Lind et al. 2012), for flows without a free surface.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shifting: Option<Shifting>,
    /// Warnings (limits.rs, guardrails.rs) are errors.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub strict: bool,
    /// The preset that filled in the keys the scene left out (presets.rs); the keys it
    /// set are in the fields above.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<Preset>,
    /// The length (m) that sets a preset's dx.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset_length: Option<f64>,
}

/// `numerics.shifting`: δr = −A h U dt ∇C after each step.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Shifting {
    /// A (Skillen et al. 2013 use 2)
    pub coefficient: f64,
}

/// A block of fluid filled with particles on a Cartesian lattice of spacing dx.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FluidBox {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// Initial velocity (m/s), zero by default.
    #[serde(default)]
    pub velocity: Option<Vec<f64>>,
}

/// What the runner writes.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Seconds between probe samples (rows of probes.csv).
    #[serde(default = "default_probe_interval")]
    pub probe_interval: f64,
    /// Seconds between VTK snapshots of the particles; absent means none.
    #[serde(default)]
    pub vtk_interval: Option<f64>,
    /// The snapshots' file format: VTK XML PolyData (binary) or legacy ASCII VTK.
    #[serde(default, skip_serializing_if = "VtkFormat::is_default")]
    pub vtk_format: VtkFormat,
    /// The per-particle fields a snapshot holds (the positions always).
    #[serde(
        default = "SnapshotField::all",
        skip_serializing_if = "SnapshotField::is_all"
    )]
    pub fields: Vec<SnapshotField>,
    /// The runner draws DIR/probes.png at the end (`houle plot`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub plot: bool,
}

/// The format of the particle snapshots (`output.vtk_format`).
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum VtkFormat {
    /// VTK XML PolyData, `.vtp`, binary appended data, with a `.pvd` time series.
    #[default]
    Xml,
    /// Legacy ASCII VTK, `.vtk`, one file per snapshot (and rank).
    Legacy,
}

impl VtkFormat {
    fn is_default(&self) -> bool {
        *self == VtkFormat::default()
    }
}

/// A per-particle field of the snapshots (`output.fields`).
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SnapshotField {
    Velocity,
    Density,
    Pressure,
    Id,
    /// ω = ∇ × u (src/vorticity.rs), computed only for the snapshots that ask for it.
    Vorticity,
}

impl SnapshotField {
    /// The default fields, in the order the snapshots write them (every field but the
    /// vorticity, which costs a pass over the neighbours).
    pub fn all() -> Vec<SnapshotField> {
        use SnapshotField::*;
        vec![Velocity, Density, Pressure, Id]
    }

    fn is_all(v: &[SnapshotField]) -> bool {
        *v == Self::all()
    }

    /// The field's name in the scene and in the snapshot files.
    pub fn name(&self) -> &'static str {
        match self {
            SnapshotField::Velocity => "velocity",
            SnapshotField::Density => "density",
            SnapshotField::Pressure => "pressure",
            SnapshotField::Id => "id",
            SnapshotField::Vorticity => "vorticity",
        }
    }

    /// Values per particle in a `dim`-dimensional scene (vectors padded to 3, as VTK has
    /// them; the vorticity has 1 component in 2D).
    pub fn components(&self, dim: usize) -> usize {
        match self {
            SnapshotField::Velocity => 3,
            SnapshotField::Vorticity => crate::vorticity::components(dim),
            _ => 1,
        }
    }
}

/// The MPI decomposition (ignored by a serial simulation).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Parallel {
    /// Steps between slab rebalances (0: never; the slabs chosen at creation stay).
    #[serde(default = "default_rebalance_interval")]
    pub rebalance_interval: u32,
}

impl Default for Parallel {
    fn default() -> Self {
        Parallel {
            rebalance_interval: default_rebalance_interval(),
        }
    }
}

fn default_rebalance_interval() -> u32 {
    100
}

impl Default for Output {
    fn default() -> Self {
        Output {
            probe_interval: default_probe_interval(),
            vtk_interval: None,
            vtk_format: VtkFormat::default(),
            fields: SnapshotField::all(),
            plot: false,
        }
    }
}

fn default_rest_density() -> f64 {
    1000.0
}
fn default_sound_speed_factor() -> f64 {
    10.0
}
fn default_gamma() -> f64 {
    7.0
}
fn default_true() -> bool {
    true
}
fn default_kernel() -> KernelKind {
    KernelKind::Gaussian
}
fn default_h_over_dx() -> f64 {
    1.33
}
fn default_integrator() -> IntegratorKind {
    IntegratorKind::Rk2
}
fn default_cfl() -> f64 {
    0.2
}
fn default_viscosity() -> Viscosity {
    Viscosity::NONE
}
fn default_diffusion() -> DensityDiffusion {
    DensityDiffusion::None
}
fn default_ghost_pressure() -> GhostPressure {
    GhostPressure::Mirror
}
fn default_verlet_interval() -> u32 {
    40
}
fn default_reorder_interval() -> u32 {
    20
}
fn default_density_limit() -> f64 {
    0.5
}
fn default_probe_interval() -> f64 {
    0.001
}

fn err<T>(msg: String) -> Result<T> {
    Err(HouleError::Scene(msg))
}

fn check_finite(key: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        err(format!("{key} = {v}: must be a finite number"))
    }
}

fn check_positive(key: &str, v: f64) -> Result<()> {
    check_finite(key, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        err(format!("{key} = {}: must be > 0", crate::limits::num(v)))
    }
}

fn check_vec(key: &str, v: &[f64], dim: usize) -> Result<()> {
    if v.len() != dim {
        return err(format!(
            "{key} = {v:?}: must have {dim} components (dim = {dim})"
        ));
    }
    for (k, x) in v.iter().enumerate() {
        check_finite(&format!("{key}[{k}]"), *x)?;
    }
    Ok(())
}

impl Scene {
    /// Parses and validates a scene from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Scene> {
        let scene: Scene = match presets::expand(text)? {
            None => toml::from_str(text),
            Some(table) => table.try_into(),
        }
        .map_err(|e| HouleError::Scene(e.to_string()))?;
        scene.validate()?;
        Ok(scene)
    }

    /// Reads, parses and validates a scene file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Scene> {
        Scene::read_file(path).map(|(_, scene)| scene)
    }

    /// Reads and parses a scene file; returns its text too (MPI ranks compare it).
    pub fn read_file(path: impl AsRef<Path>) -> Result<(String, Scene)> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| {
            HouleError::Io(format!("cannot read scene file {}: {e}", path.display()))
        })?;
        let mut scene = Scene::from_toml_str(&text).map_err(|e| match e {
            HouleError::Scene(m) => HouleError::Scene(format!("{}: {m}", path.display())),
            other => other,
        })?;
        // a paddle file is relative to the scene file; kept absolute, so that the copy of
        // the scene in an output directory (or a checkpoint) still finds it
        if let Some(w) = scene.wavemaker.as_mut()
            && let Some(p) = w.path.as_mut()
        {
            let dir = path.parent().unwrap_or(Path::new(""));
            let joined = dir.join(&*p);
            let abs = std::path::absolute(&joined).unwrap_or(joined);
            *p = abs.to_string_lossy().into_owned();
        }
        Ok((text, scene))
    }

    /// The scene as TOML text: parsing it gives back an equal scene.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scene serialises")
    }

    /// Speed of sound c0 (m/s).
    pub fn sound_speed(&self) -> f64 {
        match self.fluid.sound_speed {
            Some(c) => c,
            None => {
                let g = self.gravity_norm();
                let depth = self.fluid.reference_depth.unwrap_or(f64::NAN);
                self.fluid.sound_speed_factor * (2.0 * g * depth).sqrt()
            }
        }
    }

    /// The equation of state.
    pub fn eos(&self) -> crate::eos::Tait {
        let f = &self.fluid;
        crate::eos::Tait::new(f.rest_density, self.sound_speed(), f.eos_exponent)
            .with_background(f.background_pressure.unwrap_or(0.0))
    }

    /// The kernel's support radius (m).
    pub fn support(&self) -> f64 {
        let n = &self.numerics;
        crate::kernel::Kernel::support_factor(n.kernel) * (n.h_over_dx * n.dx)
    }

    /// The keys that set c0, with their values (for messages).
    pub fn sound_speed_keys(&self) -> String {
        let num = crate::limits::num;
        let f = &self.fluid;
        match (f.sound_speed, f.reference_depth) {
            (Some(c), _) => format!("fluid.sound_speed = {}", num(c)),
            (None, h) => format!(
                "fluid.gravity = {:?}, fluid.sound_speed_factor = {} and fluid.reference_depth \
                 = {}",
                f.gravity,
                num(f.sound_speed_factor),
                h.map_or("(absent)".to_string(), num)
            ),
        }
    }

    /// The acceleration of the momentum equation's body force: gravity plus
    /// `fluid.body_force` (m/s²).
    pub fn body_acceleration(&self) -> Vec<f64> {
        match &self.fluid.body_force {
            Some(b) => self
                .fluid
                .gravity
                .iter()
                .zip(b)
                .map(|(g, b)| g + b)
                .collect(),
            None => self.fluid.gravity.clone(),
        }
    }

    /// |g| (m/s²).
    /// The hydrostatic density gradient the Fourtakas form of the density diffusion
    /// removes, ρ0 g / c0² (kg/m⁴ per axis; zero for every other form): the density
    /// difference of still water between x_j and x_i is this dotted with x_j − x_i (Tait's
    /// law linearised at ρ0, dρ/dp = 1/c0²).
    pub fn hydrostatic_density_gradient(&self) -> Vec<f64> {
        let k = if self.numerics.density_diffusion.hydrostatic() {
            self.fluid.rest_density / self.sound_speed().powi(2)
        } else {
            0.0
        };
        self.fluid.gravity.iter().map(|g| k * g).collect()
    }

    pub fn gravity_norm(&self) -> f64 {
        self.fluid.gravity.iter().map(|x| x * x).sum::<f64>().sqrt()
    }

    /// The depth the wave theory uses: the wavemaker's `depth`, else the still-water depth.
    pub fn wave_depth(&self) -> f64 {
        self.wavemaker
            .as_ref()
            .and_then(|w| w.depth)
            .unwrap_or_else(|| crate::wavemaker::still_depth(self))
    }
}
