//! The `[beam]` section: geometry, material, mesh and the structure (supports, intermediate
//! supports, added and point masses, springs, camber).
//!
//! Intermediate supports, point masses and springs sit on nodes (the error names the nearest
//! node positions), each node at most once per list; intermediate supports lie strictly inside
//! the beam and carry no spring (v = 0 there already). The structure must keep at least two
//! free bending DOFs (a clamped-clamped single element has none).

use super::ranges::{
    BEAM_ADDED_MASS_PER_LENGTH, BEAM_AREA, BEAM_DENSITY, BEAM_ELEMENTS, BEAM_LENGTH,
    BEAM_POINT_MASS, BEAM_SECOND_MOMENT, BEAM_SPRING_STIFFNESS, BEAM_YOUNGS_MODULUS, bound, number,
};
use crate::assembly::{BeamMatrices, Mesh};
use crate::error::{InputError, quote};
use crate::model::{Beam, Camber, PointMass, Spring, Supports};
use crate::scenario::BeamSection;

/// Checks `[beam]` and builds the [`Beam`].
pub(super) fn beam(b: &BeamSection) -> Result<Beam, InputError> {
    let length = BEAM_LENGTH.check("beam.length", b.length)?;
    if !BEAM_ELEMENTS.contains(b.elements as f64) {
        return Err(InputError::new(
            "beam.elements",
            format!(
                "must be a whole number in {BEAM_ELEMENTS} (got {})",
                b.elements
            ),
        ));
    }
    let mut beam = Beam {
        length,
        elements: b.elements as usize,
        youngs_modulus: BEAM_YOUNGS_MODULUS.check("beam.youngs_modulus", b.youngs_modulus)?,
        density: BEAM_DENSITY.check("beam.density", b.density)?,
        area: BEAM_AREA.check("beam.area", b.area)?,
        second_moment: BEAM_SECOND_MOMENT.check("beam.second_moment", b.second_moment)?,
        supports: supports(b)?,
        camber: camber(b)?,
        added_mass_per_length: BEAM_ADDED_MASS_PER_LENGTH.check(
            "beam.added_mass_per_length",
            b.added_mass_per_length.unwrap_or(0.0),
        )?,
        ..Default::default()
    };
    let mesh = Mesh::of(&beam);
    beam.intermediate_supports = intermediate_supports(b, &mesh)?;
    beam.point_masses = point_masses(b, &mesh)?;
    beam.springs = springs(b, &mesh, &beam.intermediate_supports)?;
    free_bending_dofs(&beam, &mesh)?;
    Ok(beam)
}

/// `beam.supports`, `"pinned-pinned"` by default.
fn supports(b: &BeamSection) -> Result<Supports, InputError> {
    let Some(name) = b.supports.as_deref() else {
        return Ok(Supports::default());
    };
    Supports::from_name(name).ok_or_else(|| {
        let names: Vec<String> = Supports::ALL
            .iter()
            .map(|s| format!("\"{}\"", s.name()))
            .collect();
        InputError::new(
            "beam.supports",
            format!("must be one of {} (got {})", names.join(", "), quote(name)),
        )
    })
}

/// `beam.camber`, `"none"` by default.
fn camber(b: &BeamSection) -> Result<Camber, InputError> {
    match b.camber.as_deref() {
        None | Some("none") => Ok(Camber::None),
        Some("self-weight") => Ok(Camber::SelfWeight),
        Some(other) => Err(InputError::new(
            "beam.camber",
            format!("must be \"none\" or \"self-weight\" (got {})", quote(other)),
        )),
    }
}

/// The node at `x` (m), or an error on `field` naming the nearest nodes. `x` must lie in
/// [lo, hi] (m).
fn on_node(field: &str, x: f64, mesh: &Mesh, lo: f64, hi: f64) -> Result<usize, InputError> {
    if !(x.is_finite() && x >= lo && x <= hi) {
        return Err(InputError::new(
            field,
            format!(
                "must be a position in [{}, {}] m (got {})",
                number(lo),
                number(hi),
                number(x)
            ),
        ));
    }
    let k = x / mesh.h;
    let j = k.round();
    if (k - j).abs() > 1e-9 {
        let (a, b) = (k.floor(), k.ceil().min(mesh.elements as f64));
        return Err(InputError::new(
            field,
            format!(
                "{} m is not on a node (h = {} m); nearest nodes: {} m (node {}) and {} m (node {})",
                number(x),
                number(mesh.h),
                bound(a * mesh.h),
                a as usize,
                bound(b * mesh.h),
                b as usize
            ),
        ));
    }
    Ok(j as usize)
}

/// Refuses a second entry on a node already listed.
fn once(field: &str, node: usize, seen: &mut Vec<usize>, mesh: &Mesh) -> Result<(), InputError> {
    if seen.contains(&node) {
        return Err(InputError::new(
            field,
            format!(
                "node {node} ({} m) is listed twice; give each node once",
                bound(node as f64 * mesh.h)
            ),
        ));
    }
    seen.push(node);
    Ok(())
}

/// `beam.intermediate_supports`: distinct nodes strictly inside (0, L), returned ascending.
fn intermediate_supports(b: &BeamSection, mesh: &Mesh) -> Result<Vec<f64>, InputError> {
    let mut nodes = Vec::new();
    for (i, &x) in b.intermediate_supports.iter().flatten().enumerate() {
        let field = format!("beam.intermediate_supports[{i}]");
        let j = on_node(&field, x, mesh, 0.0, mesh.length)?;
        if j == 0 || j == mesh.elements {
            return Err(InputError::new(
                field,
                format!(
                    "must lie inside the beam, in (0, {}) m: the ends take beam.supports (got {})",
                    number(mesh.length),
                    number(x)
                ),
            ));
        }
        once(&field, j, &mut nodes, mesh)?;
    }
    nodes.sort_unstable();
    Ok(nodes.iter().map(|&j| j as f64 * mesh.h).collect())
}

/// `beam.point_masses`: masses on distinct nodes.
fn point_masses(b: &BeamSection, mesh: &Mesh) -> Result<Vec<PointMass>, InputError> {
    let mut nodes = Vec::new();
    let mut out = Vec::new();
    for (i, p) in b.point_masses.iter().flatten().enumerate() {
        let field = format!("beam.point_masses[{i}].x");
        let j = on_node(&field, p.x, mesh, 0.0, mesh.length)?;
        once(&field, j, &mut nodes, mesh)?;
        out.push(PointMass {
            x: j as f64 * mesh.h,
            mass: BEAM_POINT_MASS.check(&format!("beam.point_masses[{i}].mass"), p.mass)?,
        });
    }
    Ok(out)
}

/// `beam.springs`: springs on distinct nodes, none on an intermediate support.
fn springs(b: &BeamSection, mesh: &Mesh, supports: &[f64]) -> Result<Vec<Spring>, InputError> {
    let mut nodes = Vec::new();
    let mut out = Vec::new();
    for (i, s) in b.springs.iter().flatten().enumerate() {
        let field = format!("beam.springs[{i}].x");
        let j = on_node(&field, s.x, mesh, 0.0, mesh.length)?;
        once(&field, j, &mut nodes, mesh)?;
        let x = j as f64 * mesh.h;
        if supports.contains(&x) {
            return Err(InputError::new(
                field,
                format!(
                    "{} m is an intermediate support (v = 0 there): a spring on it would do nothing; remove one of the two",
                    number(x)
                ),
            ));
        }
        out.push(Spring {
            x,
            stiffness: BEAM_SPRING_STIFFNESS
                .check(&format!("beam.springs[{i}].stiffness"), s.stiffness)?,
        });
    }
    Ok(out)
}

/// At least two bending DOFs stay free (the modal analysis and the damping ratio's default
/// frequencies need two modes).
fn free_bending_dofs(beam: &Beam, mesh: &Mesh) -> Result<(), InputError> {
    let (fixed, _) = BeamMatrices::constraints(beam, mesh);
    let free = 2 * mesh.nodes() - fixed.len();
    if free < 2 {
        return Err(InputError::new(
            "beam.elements",
            format!(
                "{} elements leave {free} free bending DOFs with these supports; at least 2 are needed (use more elements)",
                beam.elements
            ),
        ));
    }
    Ok(())
}

/// The nodal scheme is the paper's pin–roller model: it refuses every structure key.
pub(super) fn nodal_refuses(b: &BeamSection) -> Result<(), InputError> {
    let given = [
        ("beam.supports", b.supports.is_some()),
        (
            "beam.intermediate_supports",
            b.intermediate_supports.is_some(),
        ),
        (
            "beam.added_mass_per_length",
            b.added_mass_per_length.is_some(),
        ),
        ("beam.camber", b.camber.is_some()),
        ("beam.point_masses", b.point_masses.is_some()),
        ("beam.springs", b.springs.is_some()),
    ];
    match given.iter().find(|(_, set)| *set) {
        Some((key, _)) => Err(InputError::new(
            *key,
            "is not supported by the nodal scheme (the paper's pin-roller beam); use solver.scheme = \"continuous\"",
        )),
        None => Ok(()),
    }
}
