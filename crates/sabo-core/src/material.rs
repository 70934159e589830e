//! Materials of particles and walls (docs/physics.md section 4, section 7).

/// Elastic and frictional constants of a body's material, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Density `rho` (kg/m^3); unused for walls.
    pub density: f64,
    /// Young's modulus `E` (Pa), eq. 19.
    pub youngs_modulus: f64,
    /// Poisson's ratio `nu`, eq. 19.
    pub poisson_ratio: f64,
    /// Coefficient of friction `mu`, eq. 18.
    pub friction: f64,
}

impl Material {
    /// The paper's fill (section 3 / docs/physics.md section 7): rho = 2.69
    /// gf/cm^3, E = 750 kgf/cm^2, nu = 0.3, mu = 0.577, in SI.
    pub fn paper_fill() -> Self {
        Self {
            density: 2690.0,
            youngs_modulus: 750.0 * crate::units::KGF_PER_CM2_IN_PA,
            poisson_ratio: 0.3,
            friction: 0.577,
        }
    }

    /// The compliance factor `(1 - nu^2) / E` (1/Pa) that enters the
    /// compliance-sum form of eq. 19.
    pub fn compliance(&self) -> f64 {
        (1.0 - self.poisson_ratio * self.poisson_ratio) / self.youngs_modulus
    }
}

/// Index of a [`Material`] in the [`crate::Materials`] table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, bevy_ecs::component::Component)]
#[component(summary_tick)]
pub struct MaterialId(pub u16);
