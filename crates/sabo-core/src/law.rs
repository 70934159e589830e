//! The contact law: incremental normal and shear springs with dashpots, no
//! tension, Coulomb slip, and the stiffness of eq. 19 (paper eqs. 14-19,
//! docs/physics.md section 4). Pure functions on plain values, tested directly.

/// How the normal stiffness `k_n` of a contact is found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stiffness {
    /// Eq. 19 in its compliance-sum form,
    /// `1/k_n = (2/pi) sum_k (1 - nu_k^2)/E_k (1/3 + ln(4 r_k / B))`,
    /// from the contact width `B` and each body's radius of curvature `r_k`
    /// at the contact (a wall's `r_k` is its effective length).
    Paper,
    /// Constant stiffnesses `k_n` (N/m); `k_s = s k_n` still applies.
    Constant {
        /// Normal stiffness (N/m).
        normal: f64,
    },
}

/// Which mass sets the dashpot coefficient `eta_n = 2 zeta sqrt(m k_n)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DampingMass {
    /// The element's mass, as the paper writes (eq. 19). Between two
    /// particles "the element" is taken as the lighter of the two (equal
    /// particles, the paper's case, make the choice moot); at a wall it is
    /// the particle's mass. With `zeta = 1` this is critical damping at a
    /// wall and over-critical (`sqrt 2`) between equal particles.
    #[default]
    Element,
    /// The pair's reduced mass `m_i m_j / (m_i + m_j)` (the particle's mass
    /// at a wall): `zeta` is then the damping ratio of the pair.
    Reduced,
}

/// What "no tension" clips (eq. 15).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TensionRule {
    /// The paper: when the spring force `e_n` would turn negative, spring
    /// and dashpot forces, normal and shear, are all zero (eqs. 15, 17);
    /// while `e_n >= 0` the dashpot may pull (`f_n < 0`).
    #[default]
    Spring,
    /// No tension on the total force: `f_n = max(e_n + d_n, 0)`, the rule of
    /// Schwager & Poeschel (2007, Granular Matter 9, "Coefficient of
    /// restitution and linear dashpot model revisited").
    TotalForce,
}

/// Parameters of the contact law, the same for every contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLaw {
    /// How `k_n` is found.
    pub stiffness: Stiffness,
    /// `s = k_s / k_n` (eq. 19; the paper uses 0.25).
    pub shear_ratio: f64,
    /// Multiplier `zeta` of the paper's `eta_n = 2 sqrt(m k_n)`; 1 is the
    /// paper. `eta_s = eta_n sqrt(s)` (eq. 19).
    pub damping_ratio: f64,
    /// Which mass enters `eta_n`.
    pub damping_mass: DampingMass,
    /// The no-tension rule.
    pub tension: TensionRule,
    /// Bounds on `x = 4 r / B` in eq. 19 (see [`StiffnessClamp`]).
    pub clamp: StiffnessClamp,
}

impl Default for ContactLaw {
    fn default() -> Self {
        Self {
            stiffness: Stiffness::Paper,
            shear_ratio: 0.25,
            damping_ratio: 1.0,
            damping_mass: DampingMass::Element,
            tension: TensionRule::Spring,
            clamp: StiffnessClamp::default(),
        }
    }
}

/// The guard on eq. 19. Each body's term uses `x = 4 r_k / B`; `B -> 0` at
/// first touch sends `ln x -> inf` and `k_n -> 0`, and a chord longer than
/// `2 r_k` (deep overlap at a sharp tip) makes `ln x < ln 2` and the term
/// small or negative. So `x` is clamped to `[min_x, max_x]`; each clamp is
/// counted in the run diagnostics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StiffnessClamp {
    /// Lower bound of `x = 4 r / B`. Default 2: a chord no longer than the
    /// diameter of the osculating circle, the largest a circle allows.
    pub min_x: f64,
    /// Upper bound of `x`. Default 4e4: `B >= 1e-4 r`; at the bound `k_n` is
    /// about a sixth of its value at `B = 0.1 r`, so touching contacts are
    /// soft but never of zero stiffness.
    pub max_x: f64,
}

impl Default for StiffnessClamp {
    fn default() -> Self {
        Self { min_x: 2.0, max_x: 4e4 }
    }
}

/// Which bound of [`StiffnessClamp`] was applied in one stiffness
/// evaluation (both bodies counted).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClampCount {
    /// Times `x` was below `min_x` and raised to it (chord too long for the
    /// curvature: deep overlap).
    pub long_chord: u64,
    /// Times `x` was above `max_x` and lowered to it (chord too short:
    /// first touch).
    pub short_chord: u64,
}

impl ClampCount {
    /// Adds another count.
    pub fn add(&mut self, o: ClampCount) {
        self.long_chord += o.long_chord;
        self.short_chord += o.short_chord;
    }
}

/// One body's side of a contact, as the stiffness needs it.
#[derive(Clone, Copy, Debug)]
pub struct Side {
    /// The body's material's compliance factor `(1 - nu^2) / E` (1/Pa),
    /// [`crate::Material::compliance`] (computed once per material and step by
    /// the contacts pass).
    pub compliance: f64,
    /// Radius of curvature at the contact (m); for a wall, its effective
    /// length.
    pub curvature_radius: f64,
}

impl ContactLaw {
    /// Normal stiffness `k_n` (N/m per thickness `t`) of a contact of width
    /// `width` (m) between `i` and `j` (eq. 19, compliance-sum form), and
    /// the clamps applied.
    ///
    /// Eq. 19 is per unit thickness: for a slab of thickness `t` the
    /// stiffness is `t` times larger.
    pub fn normal_stiffness(&self, width: f64, i: Side, j: Side, thickness: f64) -> (f64, ClampCount) {
        match self.stiffness {
            Stiffness::Constant { normal } => (normal, ClampCount::default()),
            Stiffness::Paper => {
                let mut clamps = ClampCount::default();
                let mut clamped = |s: Side| {
                    let x = 4.0 * s.curvature_radius / width;
                    // NaN (B = 0 with r = 0 cannot occur, but 0/0 would) and
                    // +inf (B = 0) both count as a short chord.
                    if x < self.clamp.min_x {
                        clamps.long_chord += 1;
                        self.clamp.min_x
                    } else if x > self.clamp.max_x || x.is_nan() {
                        clamps.short_chord += 1;
                        self.clamp.max_x
                    } else {
                        x
                    }
                };
                let (x_i, x_j) = (clamped(i), clamped(j));
                let (c_i, c_j) = (i.compliance, j.compliance);
                // Same material (the paper's case): one logarithm, eq. 19 as
                // printed, `c (2/3 + ln(x_i x_j))`.
                let sum = if c_i == c_j {
                    c_i * (2.0 / 3.0 + (x_i * x_j).ln())
                } else {
                    c_i * (1.0 / 3.0 + x_i.ln()) + c_j * (1.0 / 3.0 + x_j.ln())
                };
                (thickness / (std::f64::consts::FRAC_2_PI * sum), clamps)
            }
        }
    }

    /// Dashpot coefficients `(eta_n, eta_s)` (N s/m) for stiffness `k_n`
    /// and the two masses (`m_j = None` for a wall): `eta_n = 2 zeta
    /// sqrt(m k_n)`, `eta_s = eta_n sqrt(s)` (eq. 19).
    pub fn damping(&self, k_n: f64, m_i: f64, m_j: Option<f64>) -> (f64, f64) {
        self.damping_of_mass(k_n, self.damping_mass_of(m_i, m_j))
    }

    /// The mass `m` that enters `eta_n` for the two masses (`m_j = None`
    /// for a wall): the owner's at a wall, else the smaller or the reduced
    /// mass `m_i m_j / (m_i + m_j)` ([`DampingMass`]). It depends only on
    /// the pair, so a contact under eq. 19's stiffness computes it once.
    #[inline]
    pub fn damping_mass_of(&self, m_i: f64, m_j: Option<f64>) -> f64 {
        match (self.damping_mass, m_j) {
            (_, None) => m_i,
            (DampingMass::Element, Some(m_j)) => m_i.min(m_j),
            (DampingMass::Reduced, Some(m_j)) => m_i * m_j / (m_i + m_j),
        }
    }

    /// The dashpot coefficients `(eta_n, eta_s)` for stiffness `k_n` and
    /// the damping mass `m` ([`ContactLaw::damping_mass_of`]), eq. 19.
    #[inline]
    pub fn damping_of_mass(&self, k_n: f64, m: f64) -> (f64, f64) {
        self.damping_of_mass_with(k_n, m, self.shear_damping_factor())
    }

    /// `eta_s / eta_n = sqrt(s)` (eq. 19): the same for every contact, so
    /// a pass over many contacts takes it once
    /// ([`ContactLaw::damping_of_mass_with`]).
    #[inline]
    pub fn shear_damping_factor(&self) -> f64 {
        self.shear_ratio.sqrt()
    }

    /// [`ContactLaw::damping_of_mass`] with `factor`, the law's
    /// [`ContactLaw::shear_damping_factor`], already at hand.
    #[inline]
    pub fn damping_of_mass_with(&self, k_n: f64, m: f64, factor: f64) -> (f64, f64) {
        let eta_n = 2.0 * self.damping_ratio * (m * k_n).sqrt();
        (eta_n, eta_n * factor)
    }
}

/// The spring history of one contact: the accumulated spring forces
/// `e_n`, `e_s` (N), eqs. 14 and 16, and the rolling spring's moment
/// `M_r^k` (N m) of [`RollingResistance`] (zero while it is off).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpringState {
    /// Normal spring force `e_n` (N), compressive positive.
    pub normal: f64,
    /// Shear spring force `e_s` (N).
    pub shear: f64,
    /// Rolling spring moment `M_r^k` on the owner (N m, counter-clockwise
    /// positive); always zero without rolling resistance.
    pub rolling: f64,
}

/// Rolling resistance at every contact, the elastic-plastic spring-dashpot
/// model ("model C", EPSD) of Ai, Chen, Rotter and Ooi (2011, "Assessment
/// of rolling resistance models in discrete element simulations", Powder
/// Technology 206, 269-282). Optional and off by default: the paper's law
/// has no rolling resistance (docs/physics.md section 4, "Rolling
/// resistance").
///
/// Per step, with the relative rotation `dtheta_r = dphi_i - dphi_j` (the
/// owner's less the partner's; a wall does not turn) and the rolling radius
/// `R_r`:
///
/// ```text
/// k_r   = 2.25 k_n mu_r^2 R_r^2                       (Ai et al. 2011, model C)
/// M_k  <- M_k - k_r dtheta_r                          (elastic spring)
/// |M_k| <= mu_r R_r e_n       (else M_k = mu_r R_r e_n sign M_k, no dashpot)
/// M_d   = -C_r dtheta_r / dt,  C_r = eta_r 2 sqrt(I_r k_r)
/// I_r   = (1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2))^-1 (a wall: the first term only)
/// ```
///
/// `M_k + M_d` acts on the owner and its opposite on the partner; forces
/// are unchanged. For ellipses `r_k` is the distance from body k's centre
/// to the contact point (its lever arm, `|r_k|`) and `R_r = r_i r_j / (r_i
/// + r_j)` (`r_i` at a wall): for circles these are the radius less half
/// the overlap, the model's `R_r` to within the overlap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingResistance {
    /// Coefficient of rolling resistance `mu_r` (dimensionless, > 0): the
    /// limit moment is `mu_r R_r e_n`, and a disc is held on an incline up
    /// to `atan(mu_r)`.
    pub coefficient: f64,
    /// Rolling viscous damping ratio `eta_r` (>= 0) of the critical
    /// `2 sqrt(I_r k_r)`; the dashpot acts only while the spring is below
    /// its limit.
    pub damping_ratio: f64,
}

impl RollingResistance {
    /// Advances the rolling spring `spring` (N m) by the relative rotation
    /// `dtheta` (rad) over a step `dt` (s) and returns the moment on the
    /// owner `M_k + M_d` (N m), for normal stiffness `k_n` (N/m), normal
    /// spring force `e_n` (N; the limit is never negative), rolling radius
    /// `r_r` (m) and equivalent inertia `i_r` (kg m^2) (the equations of
    /// [`RollingResistance`]).
    #[expect(
        clippy::too_many_arguments,
        reason = "the rolling spring's inputs, one argument per symbol of the equations"
    )]
    #[inline]
    pub fn advance(&self, spring: &mut f64, dtheta: f64, dt: f64, k_n: f64, e_n: f64, r_r: f64, i_r: f64) -> f64 {
        let mu_r = self.coefficient;
        let k_r = 2.25 * k_n * mu_r * mu_r * r_r * r_r;
        *spring -= k_r * dtheta;
        let limit = mu_r * r_r * e_n.max(0.0);
        if spring.abs() >= limit {
            *spring = limit.copysign(*spring);
            return *spring;
        }
        let c_r = self.damping_ratio * 2.0 * (i_r * k_r).sqrt();
        *spring - c_r * dtheta / dt
    }
}

/// The force at one contact after a step: total normal and shear forces
/// `f_n`, `f_s` (eqs. 14, 16) and whether the contact slipped (eq. 18).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// `f_n = e_n + d_n` (N), positive pushing the bodies apart.
    pub normal: f64,
    /// `f_s = e_s + d_s` (N).
    pub shear: f64,
    /// True when the Coulomb limit of eq. 18 was reached.
    pub slipping: bool,
}

/// Advances the springs of one contact by the displacement increments
/// `du_n` (approach, m) and `du_s` (m) over one step `dt` (s), with
/// stiffnesses `k_n`, `k_s` and dashpots `eta_n`, `eta_s`, friction `mu`
/// (paper eqs. 14-18); `f` is the fraction of the step's displacement that
/// loads the springs (1 but on a contact's first step, see
/// [`crate::contact_force::first_step_fraction`]):
///
/// ```text
/// e_n <- e_n + k_n f du_n ;  d_n = eta_n du_n / dt          (14)
/// e_s <- e_s + k_s f du_s ;  d_s = eta_s du_s / dt          (16)
/// if e_n < 0: e_n = d_n = e_s = d_s = 0                      (15, 17)
/// if |e_s| > mu e_n: e_s = mu e_n sign(e_s), d_s = 0          (18)
/// ```
///
/// With [`TensionRule::TotalForce`], eq. 15 is replaced by clipping the
/// total normal force at zero.
#[expect(
    clippy::too_many_arguments,
    reason = "the contact law's inputs, one argument per symbol of eqs. 12-17"
)]
pub fn advance_springs(
    state: &mut SpringState,
    rule: TensionRule,
    du_n: f64,
    du_s: f64,
    f: f64,
    dt: f64,
    k_n: f64,
    k_s: f64,
    eta_n: f64,
    eta_s: f64,
    mu: f64,
) -> ContactForce {
    state.normal += k_n * du_n * f;
    state.shear += k_s * du_s * f;
    let mut d_n = eta_n * du_n / dt;
    let mut d_s = eta_s * du_s / dt;
    if state.normal < 0.0 {
        *state = SpringState::default();
        return ContactForce::default();
    }
    let limit = mu * state.normal;
    let mut slipping = false;
    if state.shear.abs() > limit {
        state.shear = limit.copysign(state.shear);
        d_s = 0.0;
        slipping = true;
    }
    if rule == TensionRule::TotalForce && state.normal + d_n < 0.0 {
        d_n = -state.normal;
    }
    ContactForce {
        normal: state.normal + d_n,
        shear: state.shear + d_s,
        slipping,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Material;

    fn side(material: &Material, r: f64) -> Side {
        Side {
            compliance: material.compliance(),
            curvature_radius: r,
        }
    }

    #[test]
    fn eq19_as_printed_for_one_material() {
        let m = Material::paper_fill();
        let law = ContactLaw::default();
        let (r1, r2, b) = (0.07, 0.05, 0.01);
        let (k, clamps) = law.normal_stiffness(b, side(&m, r1), side(&m, r2), 1.0);
        let nu2 = 1.0 - m.poisson_ratio * m.poisson_ratio;
        let printed = std::f64::consts::PI * m.youngs_modulus
            / (2.0 * nu2 * (2.0 / 3.0 + (4.0 * r1 / b).ln() + (4.0 * r2 / b).ln()));
        // Same formula rearranged: agreement to a few ulps.
        assert!((k - printed).abs() <= 1e-14 * printed, "{k} vs {printed}");
        assert_eq!(clamps, ClampCount::default());
        // Per thickness t the stiffness scales with t.
        let (k2, _) = law.normal_stiffness(b, side(&m, r1), side(&m, r2), 2.0);
        assert!((k2 - 2.0 * k).abs() <= 1e-14 * k);
    }

    #[test]
    fn compliance_sum_for_two_materials() {
        let soft = Material::paper_fill();
        let steel = Material {
            youngs_modulus: 2.0e11,
            ..soft
        };
        let law = ContactLaw::default();
        let (r1, r2, b) = (0.07, 1.0, 0.02);
        let (k, _) = law.normal_stiffness(b, side(&soft, r1), side(&steel, r2), 1.0);
        let c = |m: &Material, r: f64| {
            (1.0 - m.poisson_ratio.powi(2)) / m.youngs_modulus * (1.0 / 3.0 + (4.0 * r / b).ln())
        };
        let expected = 1.0 / (std::f64::consts::FRAC_2_PI * (c(&soft, r1) + c(&steel, r2)));
        assert!((k - expected).abs() <= 1e-14 * expected);
        // A rigid-ish wall makes the contact stiffer than a same-material one.
        let (k_same, _) = law.normal_stiffness(b, side(&soft, r1), side(&soft, r2), 1.0);
        assert!(k > k_same);
    }

    #[test]
    fn clamps_are_applied_and_counted() {
        let m = Material::paper_fill();
        let law = ContactLaw::default();
        // B = 0 (first touch): x -> inf, clamped to max_x for both bodies.
        let (k0, c0) = law.normal_stiffness(0.0, side(&m, 0.07), side(&m, 0.07), 1.0);
        assert!(k0.is_finite() && k0 > 0.0);
        assert_eq!(
            c0,
            ClampCount {
                long_chord: 0,
                short_chord: 2
            }
        );
        let (k_at_bound, _) = law.normal_stiffness(4.0 * 0.07 / law.clamp.max_x, side(&m, 0.07), side(&m, 0.07), 1.0);
        assert!((k0 - k_at_bound).abs() <= 1e-12 * k0);
        // A chord longer than the osculating diameter: x raised to min_x.
        let (k1, c1) = law.normal_stiffness(0.5, side(&m, 0.07), side(&m, 0.07), 1.0);
        assert_eq!(
            c1,
            ClampCount {
                long_chord: 2,
                short_chord: 0
            }
        );
        assert!(k1.is_finite() && k1 > 0.0);
    }

    /// One step of [`advance_springs`] with the tests' constants: dt = 1e-4
    /// s, k_n = 1e6, k_s = 2.5e5, eta_s = 5, mu = 0.5, no first-step
    /// fraction; `eta_n` given.
    fn spring(s: &mut SpringState, rule: TensionRule, du_n: f64, du_s: f64, eta_n: f64) -> ContactForce {
        advance_springs(s, rule, du_n, du_s, 1.0, 1e-4, 1e6, 2.5e5, eta_n, 5.0, 0.5)
    }

    #[test]
    fn springs_follow_eqs_14_to_18() {
        let mut s = SpringState::default();
        // Approach 1 mm with k_n = 1e6: e_n = 1000 N; shear 0.1 mm with k_s = 2.5e5.
        let f = spring(&mut s, TensionRule::Spring, 1e-3, 1e-4, 10.0);
        assert_eq!(s.normal, 1000.0);
        assert_eq!(s.shear, 25.0);
        assert_eq!(f.normal, 1000.0 + 10.0 * 1e-3 / 1e-4);
        assert_eq!(f.shear, 25.0 + 5.0 * 1e-4 / 1e-4);
        assert!(!f.slipping);
        // A large shear increment slips: e_s = mu e_n, no shear dashpot.
        let f = spring(&mut s, TensionRule::Spring, 0.0, 1e-2, 10.0);
        assert!(f.slipping);
        assert_eq!(s.shear, 500.0);
        assert_eq!(f.shear, 500.0);
        // Separation beyond the spring: all forces vanish (eqs. 15, 17).
        let f = spring(&mut s, TensionRule::Spring, -2e-3, 0.0, 10.0);
        assert_eq!(f, ContactForce::default());
        assert_eq!(s, SpringState::default());
    }

    #[test]
    fn dashpot_may_pull_under_the_paper_rule_only() {
        for (rule, pulls) in [(TensionRule::Spring, true), (TensionRule::TotalForce, false)] {
            let mut s = SpringState {
                normal: 100.0,
                ..SpringState::default()
            };
            // Receding fast: the spring stays compressed, the dashpot pulls.
            let f = spring(&mut s, rule, -1e-5, 0.0, 1e4);
            assert_eq!(f.normal < 0.0, pulls, "{rule:?}: {f:?}");
        }
    }

    #[test]
    fn rolling_spring_is_elastic_then_plastic() {
        let rr = RollingResistance {
            coefficient: 0.1,
            damping_ratio: 0.0,
        };
        // k_n = 1e6, R_r = 0.05 m: k_r = 2.25e6 * 0.01 * 0.0025 = 56.25 N m/rad;
        // limit mu_r R_r e_n = 0.1 * 0.05 * 100 = 0.5 N m.
        let mut m = 0.0;
        let moment = rr.advance(&mut m, 1e-3, 1e-4, 1e6, 100.0, 0.05, 1.0);
        assert!((m + 0.05625).abs() < 1e-15, "{m}");
        assert_eq!(moment, m);
        // A large turn reaches the limit, opposing the turn.
        let moment = rr.advance(&mut m, 1.0, 1e-4, 1e6, 100.0, 0.05, 1.0);
        // The limit to the rounding of its product (a few ulps).
        assert!((m + 0.5).abs() < 1e-15, "{m}");
        assert_eq!(moment, m);
        // Turning back unloads elastically from the limit.
        rr.advance(&mut m, -1e-3, 1e-4, 1e6, 100.0, 0.05, 1.0);
        assert!((m + 0.5 - 0.05625).abs() < 1e-15, "{m}");
        // No normal force, no rolling moment.
        let moment = rr.advance(&mut m, 1e-3, 1e-4, 1e6, 0.0, 0.05, 1.0);
        assert_eq!(moment, 0.0);
    }
}
