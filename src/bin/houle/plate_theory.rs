//! `houle plate-theory --depth 0.2 --submergence 0.05 --length 0.25 --frequency 1.224
//! [--thickness 0] [--modes 80] [--gravity 9.81] [--json]`: the reflection and
//! transmission coefficients of a submerged horizontal plate, thin or thick, by linear
//! potential theory (houle::analysis::plate_theory).

use houle::analysis::plate_theory::Plate;

/// `houle plate-theory`.
#[derive(clap::Args)]
#[command(
    after_help = "Matched eigenfunction expansions (Patarapanich 1984; Patarapanich & \
    Cheong 1989): the potential in the open water, above and below the plate as sums of \
    each region's propagating and --modes evanescent vertical modes, matched at the \
    plate's ends. The coefficients converge like 1/N (the plate's edge is singular): \
    N = 80 gives |R| to about 6e-4 for the seed's plate."
)]
pub struct PlateTheoryArgs {
    /// Water depth (m).
    #[arg(long, value_parser = super::positive)]
    depth: f64,
    /// Depth of the plate's top below the still surface (m), less than the depth.
    #[arg(long, value_parser = super::positive)]
    submergence: f64,
    /// The plate's length along the channel (m).
    #[arg(long, value_parser = super::positive)]
    length: f64,
    /// The wave's frequency (Hz).
    #[arg(long, value_parser = super::positive)]
    frequency: f64,
    /// The plate's thickness (m): 0, the default, is the thin plate of the theory's
    /// papers; a thick plate's top stays at --submergence, its end faces are vertical.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    thickness: f64,
    /// Evanescent modes per region.
    #[arg(long, default_value_t = 80, value_parser = clap::value_parser!(u32).range(1..=2000))]
    modes: u32,
    /// Gravity (m/s²).
    #[arg(long, default_value_t = 9.81, value_parser = super::positive)]
    gravity: f64,
    /// Print a JSON object (reflection_coefficient, transmission_coefficient, the moduli;
    /// reflection, transmission: [re, im] of the complex amplitudes for an incident wave of
    /// amplitude one, phases at the plate's ends; heave, pitch: [re, im] of the vertical
    /// force per unit width and its moment about the plate's centre over ρ g a, m and m²,
    /// for an incident wave of amplitude a coming from −x, phase at the upstream end).
    #[arg(long)]
    json: bool,
}

pub fn run(a: PlateTheoryArgs) -> Result<(), String> {
    let plate = Plate {
        depth: a.depth,
        submergence: a.submergence,
        length: a.length,
        thickness: a.thickness,
    };
    let w = plate
        .waves(a.frequency, a.gravity, a.modes as usize)
        .map_err(|e| format!("plate-theory: --{e}"))?;
    if a.json {
        say!(
            "{{\"depth\": {}, \"submergence\": {}, \"length\": {}, \"thickness\": {}, \"frequency\": {}, \"modes\": {}, \"reflection_coefficient\": {}, \"transmission_coefficient\": {}, \"reflection\": [{}, {}], \"transmission\": [{}, {}], \"heave\": [{}, {}], \"pitch\": [{}, {}]}}",
            a.depth,
            a.submergence,
            a.length,
            a.thickness,
            a.frequency,
            a.modes,
            w.reflection_coefficient(),
            w.transmission_coefficient(),
            w.reflection.re,
            w.reflection.im,
            w.transmission.re,
            w.transmission.im,
            w.heave.re,
            w.heave.im,
            w.pitch.re,
            w.pitch.im
        );
    } else {
        say!(
            "plate of {} m{} at {} m below the surface in {} m of water, f = {} Hz ({} modes): reflection coefficient {:.4}, transmission coefficient {:.4}; vertical force amplitude {:.4} m · ρ g a per unit width, its moment {:.5} m² · ρ g a",
            a.length,
            if a.thickness > 0.0 {
                format!(", {} m thick,", a.thickness)
            } else {
                String::new()
            },
            a.submergence,
            a.depth,
            a.frequency,
            a.modes,
            w.reflection_coefficient(),
            w.transmission_coefficient(),
            w.heave.norm(),
            w.pitch.norm()
        );
    }
    Ok(())
}
