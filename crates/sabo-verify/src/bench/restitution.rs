//! Normal impact of a disc: the restitution of the paper's linear
//! spring-dashpot (eqs. 14-15, docs/physics.md section 4) for several damping
//! ratios against its closed form, and what the paper's own law (eq. 19
//! stiffness, `eta_n = 2 sqrt(m k_n)`) gives against an independent
//! integration of the same contact ODE.

use std::f64::consts::PI;

use sabo_core::{ContactLaw, DampingMass, Integrator, Stiffness, StiffnessClamp, TensionRule};

use crate::case::{Case, Claim, Section, Table, num};
use crate::physics::{IMPACT_RADIUS, IMPACT_SPEED, Target, constant_law, cor_spring, impact, spring_rule_steps};

/// The damping ratios of the linear law checked.
pub const ZETAS: [f64; 5] = [0.05, 0.1, 0.3, 0.5, 0.7];

/// Relative tolerance of the linear law's restitution: the discretisation
/// shifts it by `O(zeta omega dt)` with `omega dt = pi / N <= 3.1e-3`, and
/// the step count is raised at heavy damping so the end-of-contact error
/// (`zeta pi / (N e)`) stays at 0.5% (`physics::spring_rule_steps`).
pub(crate) const LINEAR_TOLERANCE: f64 = 0.01;

/// Steps per contact time for the eq. 19 runs (their stiffness is about
/// 20 times the impact world's constant one, so its contact time is about
/// a fifth: this leaves about 1000 steps per contact).
const PAPER_LAW_STEPS: f64 = 5000.0;

/// Absolute tolerance on the restitution under the paper's law: the two
/// integrations differ by `O(omega dt)` of the exit speed, `omega dt` about
/// 3e-3 at 1000 steps per contact.
const PAPER_LAW_TOLERANCE: f64 = 0.01;

/// Step of the reference integration (s): RK4's error `O(h^4)` is far
/// below the engine's.
const ODE_STEP: f64 = 1e-7;
/// Longest reference integration (steps): 0.2 s.
const ODE_MAX_STEPS: usize = 2_000_000;

/// Restitution of a disc (radius `r`, mass `m`) on a wall under eq. 19
/// with damping ratio `zeta` on the element mass and the paper's
/// no-tension rule, by RK4 on `m x'' = -(e_n + eta_n x')`, `e_n' = k_n(x)
/// x'`, `eta_n = 2 zeta sqrt(m k_n)`, with the chord `B = 2 sqrt(2 r x -
/// x^2)` of a circle cut by the wall line and `k_n = pi E t / (2 (1 -
/// nu^2) (2/3 + 2 ln(4 r / B)))` (eq. 19 with the wall as the particle's
/// mirror image), `4 r / B` clamped to the law's bounds. The contact ends
/// when `e_n` turns negative (eq. 15); returns the exit over the entry
/// speed, 0 if it lasts beyond [`ODE_MAX_STEPS`] steps (about 60 contact
/// times).
pub(crate) fn paper_law_ode(zeta: f64, youngs: f64, poisson: f64, r: f64, m: f64, clamp: StiffnessClamp) -> f64 {
    let k_of = |x: f64| {
        let b = 2.0 * (2.0 * r * x - x * x).max(0.0).sqrt();
        let ratio = (4.0 * r / b).clamp(clamp.min_x, clamp.max_x);
        PI * youngs / (2.0 * (1.0 - poisson * poisson) * (2.0 / 3.0 + 2.0 * ratio.ln()))
    };
    // State (overlap, approach speed, spring force).
    let rhs = |s: [f64; 3]| {
        let k = k_of(s[0].max(0.0));
        let eta = 2.0 * zeta * (m * k).sqrt();
        [s[1], -(s[2] + eta * s[1]) / m, k * s[1]]
    };
    // About 3e4 steps per contact (the contact lasts about 3 ms).
    let h = ODE_STEP;
    let mut s = [0.0, IMPACT_SPEED, 0.0];
    for _ in 0..ODE_MAX_STEPS {
        let add = |a: [f64; 3], b: [f64; 3], f: f64| [a[0] + f * b[0], a[1] + f * b[1], a[2] + f * b[2]];
        let k1 = rhs(s);
        let k2 = rhs(add(s, k1, 0.5 * h));
        let k3 = rhs(add(s, k2, 0.5 * h));
        let k4 = rhs(add(s, k3, h));
        let next = [0, 1, 2].map(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        if next[2] < 0.0 {
            // Linear interpolation of the speed at the crossing of e_n = 0.
            let f = s[2] / (s[2] - next[2]);
            return -(s[1] + f * (next[1] - s[1])) / IMPACT_SPEED;
        }
        s = next;
    }
    0.0
}

/// The section.
pub fn run() -> Section {
    let mut sec = Section::new(
        "Normal impact: restitution",
        "A disc (r = 5 cm, the paper's density 2690 kg/m^3) hits a fixed wall, or an equal disc at rest, at 1 m/s, \
         gravity off, symplectic Euler (the paper's 'Euler's method'), the paper's no-tension rule (eq. 15: forces \
         zero once the spring force e_n turns negative).\n\n\
         Linear law: constant k_n = 1e6 N/m, eta_n = 2 zeta sqrt(m* k_n) on the pair's reduced mass m*. Its \
         restitution is e = exp(-zeta pi / sqrt(1 - zeta^2)) (the linear dashpot whose contact ends at zero \
         overlap), zero at and above critical damping.\n\n\
         Paper's law: eq. 19 stiffness from the contact width with E = 750 kgf/cm^2, nu = 0.3, and eta_n = 2 zeta \
         sqrt(m k_n) on the element's mass (zeta = 1 is the paper). Its stiffness grows with the contact width, so \
         there is no closed form: the reference is an RK4 integration of the same one-degree-of-freedom contact \
         (sabo-verify's paper_law_ode), independent of the engine's geometry, springs and integrator.",
    );
    for target in [Target::Wall, Target::Disc] {
        for zeta in ZETAS {
            let r = impact(
                target,
                constant_law(crate::physics::IMPACT_STIFFNESS, zeta, TensionRule::Spring),
                Integrator::SymplecticEuler,
                spring_rule_steps(zeta),
                3.0,
            );
            let name = format!("linear, {target:?}, zeta {zeta}");
            sec.cases.push(Case::relative(
                Claim {
                    name: &name,
                    checked: "coefficient of restitution",
                    source: "exp(-zeta pi / sqrt(1 - zeta^2))",
                    why: "O(zeta omega dt) of the discrete scheme, omega dt <= 3.1e-3",
                },
                cor_spring(zeta),
                if r.ended { r.cor } else { f64::NAN },
                LINEAR_TOLERANCE,
            ));
        }
    }
    let fill = crate::physics::material(0.5);
    let m = crate::physics::mass(IMPACT_RADIUS, IMPACT_RADIUS);
    let mut table = Table {
        caption: "Paper's law (eq. 19), disc on a wall: restitution by damping ratio".into(),
        header: vec![
            "zeta".into(),
            "sabo e".into(),
            "ODE reference e".into(),
            "linear closed form".into(),
        ],
        rows: vec![],
    };
    for zeta in [0.1, 0.3, 0.5, 1.0] {
        let law = ContactLaw {
            stiffness: Stiffness::Paper,
            damping_ratio: zeta,
            damping_mass: DampingMass::Element,
            ..ContactLaw::default()
        };
        let r = impact(Target::Wall, law, Integrator::SymplecticEuler, PAPER_LAW_STEPS, 3.0);
        let reference = paper_law_ode(
            zeta,
            fill.youngs_modulus,
            fill.poisson_ratio,
            IMPACT_RADIUS,
            m,
            law.clamp,
        );
        let measured = if r.ended || zeta >= 1.0 {
            r.cor.max(0.0)
        } else {
            f64::NAN
        };
        let name = format!("paper's law, wall, zeta {zeta}");
        sec.cases.push(Case::absolute(
            Claim {
                name: &name,
                checked: "coefficient of restitution",
                source: "RK4 of the eq. 19 contact ODE",
                why: "O(omega dt) of the exit speed, omega dt about 3e-3",
            },
            reference,
            measured,
            PAPER_LAW_TOLERANCE,
        ));
        table
            .rows
            .push(vec![num(zeta), num(measured), num(reference), num(cor_spring(zeta))]);
    }
    sec.tables.push(table);
    sec.findings.push(
        "The paper's default damping (zeta = 1 on the element mass) is critical at a wall and over-critical \
         (sqrt 2) between equal particles: a particle does not rebound at all under the paper's law."
            .to_string(),
    );
    sec
}
