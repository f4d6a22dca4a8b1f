//! The report's figures as SVG: arm drawings (Figs. 1–8), joint positions,
//! velocities and accelerations against time (Figs. 9–23, exact, with the
//! report's polynomial fits dashed beside them), torques with the effort limits
//! (Figs. 24–26), and the animations.

use rpr_dh::Robot;

use super::data::{ANIMATION_FRAMES, MotionData, Quantity};
use super::errata;
use super::typeset::{self, rate, symbol};
use crate::error::Result;
use crate::svg::arm::{self, ArmStyle};
use crate::svg::plot::{Animation, LegendEntry, Plot, Series, Shape, Swatch};

/// One figure file of the report.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File name inside the report directory, e.g. `fig09-q1.svg`.
    pub file: String,
    /// The seed report's figure number, when it has one.
    pub number: Option<u32>,
    /// Title (also the SVG's title).
    pub title: String,
    /// One-sentence caption for index.html.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

impl Figure {
    fn new(file: &str, number: Option<u32>, plot: &Plot, caption: impl Into<String>) -> Figure {
        Figure {
            file: file.to_string(),
            number,
            title: plot.title.clone(),
            caption: caption.into(),
            svg: plot.to_svg(),
        }
    }
}

const SNAP_COLORS: [&str; 6] = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"];

fn joint_symbol(robot: &Robot, j: usize) -> String {
    robot.joint(j).name.clone()
}

fn unit(robot: &Robot, j: usize, flag: &str) -> &'static str {
    crate::commands::unit_of(robot.joint(j).kind, flag)
}

/// Adds the drawing of the arm at `q` to a plot.
pub fn add_arm(plot: &mut Plot, robot: &Robot, q: &[f64], style: &ArmStyle) -> Result<()> {
    let g = arm::geometry(robot, q)?;
    plot.shapes.extend(arm::shapes(&g, style));
    Ok(())
}

fn xy_plot(title: &str) -> Plot {
    let mut p = Plot::new(title, "x (m)", "y (m)").equal();
    p.size = (720.0, 560.0);
    p
}

fn label(at: (f64, f64), text: impl Into<String>, color: &str) -> Shape {
    Shape::Label { at, text: text.into(), color: color.to_string() }
}

/// The arm at one joint vector with its frames (a schematic: Fig. 1, 2, 6, 7).
#[allow(clippy::too_many_arguments)]
pub fn arm_figure(
    file: &str,
    number: Option<u32>,
    title: &str,
    caption: &str,
    robot: &Robot,
    q: &[f64],
    frames: bool,
    coms: bool,
) -> Result<Figure> {
    let mut p = xy_plot(title);
    // The joint variables on the frame drawings without centres of mass (Figs. 1 and 2), as the report's Fig. 1.
    let variables = frames && !coms;
    add_arm(&mut p, robot, q, &ArmStyle { frames, coms, variables, ..ArmStyle::default() })?;
    let g = arm::geometry(robot, q)?;
    p.shapes.push(label(
        (g.tool.x, g.tool.y),
        format!("tool ({:.4}, {:.4}) m", g.tool.x, g.tool.y),
        "#D55E00",
    ));
    // The tool point as a one-point series, so the data is in the file and the legend says what it is.
    p.series.push(Series::new("tool point", vec![(g.tool.x, g.tool.y)]).color("#D55E00").markers());
    Ok(Figure::new(file, number, &p, caption))
}

/// A motion's tool path with the arm drawn at a few instants (Figs. 3, 5, 8).
pub fn path_figure(
    file: &str,
    number: Option<u32>,
    title: &str,
    caption: &str,
    robot: &Robot,
    d: &MotionData,
    snapshots: usize,
) -> Result<Figure> {
    let mut p = xy_plot(title);
    // A closed path (the circle) ends where it starts: take one instant more and leave
    // out the last, so the drawing shows `snapshots` distinct poses.
    let closed =
        d.pose.first().zip(d.pose.last()).is_some_and(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-9);
    let mut idx = d.snapshot_indices(if closed && snapshots > 1 { snapshots + 1 } else { snapshots });
    if closed && idx.len() > 2 {
        idx.pop();
    }
    for (k, i) in idx.into_iter().enumerate() {
        let color = SNAP_COLORS[k % SNAP_COLORS.len()];
        add_arm(
            &mut p,
            robot,
            &d.q[i],
            &ArmStyle { color: color.into(), width: 4.0, opacity: 0.8, ..ArmStyle::default() },
        )?;
        let pose = d.pose[i];
        p.shapes.push(label((pose[0], pose[1]), format!("t = {:.2} s", d.t[i]), color));
    }
    p.series.push(Series::new("tool path", d.path()).color("#000000"));
    Ok(Figure::new(file, number, &p, caption))
}

/// One joint quantity against time, optionally with the report's fitted curve dashed.
#[allow(clippy::too_many_arguments)]
fn time_figure(
    file: &str,
    number: Option<u32>,
    title: &str,
    caption: &str,
    y_label: &str,
    exact: Vec<(f64, f64)>,
    report: Option<Vec<(f64, f64)>>,
    breaks: &[f64],
) -> Figure {
    let mut p = Plot::new(title, "t (s)", y_label).series(Series::new("exact (rpr)", exact).color("#0072B2"));
    if let Some(r) = report {
        p = p.series(Series::new("ME-452 report (polynomial fit)", r).color("#D55E00").dashed());
    }
    for &b in breaks {
        p.vlines.push((b, "via point".into()));
    }
    Figure::new(file, number, &p, caption)
}

fn sample_fn(t0: f64, t1: f64, n: usize, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..=n).map(|k| t0 + (t1 - t0) * k as f64 / n as f64).map(|t| (t, f(t))).collect()
}

/// Figs. 9–26 of the pick-and-place motion: joint positions (whole motion and each
/// half), velocities, accelerations and torques with the effort limits.
///
/// `numbered`: the report's file names and figure numbers (the default run); otherwise
/// the files are named after the motion and the half-motion figures are left out.
pub fn joint_figures(robot: &Robot, d: &MotionData, report_fits: bool, numbered: bool) -> Vec<Figure> {
    let set = JointFigures::new(robot, d, report_fits, numbered);
    let mut out = set.positions();
    if numbered {
        out.extend(set.halves());
    }
    out.extend(set.rates());
    out.extend(set.torques());
    out
}

/// What the joint figures of one motion share: the robot and motion, the file naming, the
/// time span with its mid via point and the via points inside it, and whether the report's
/// fits are drawn.
struct JointFigures<'a> {
    robot: &'a Robot,
    d: &'a MotionData,
    numbered: bool,
    t0: f64,
    t1: f64,
    /// The first via point inside the span (the midpoint when there is none).
    mid: f64,
    /// The via points inside the span.
    inner: Vec<f64>,
    /// Joints drawn.
    n: usize,
    /// The report's fits drawn (asked for, and a three-joint motion).
    fits: bool,
}

impl<'a> JointFigures<'a> {
    fn new(robot: &'a Robot, d: &'a MotionData, report_fits: bool, numbered: bool) -> JointFigures<'a> {
        let (t0, t1) = d.span();
        let inner: Vec<f64> =
            d.breakpoints.iter().copied().filter(|b| *b > t0 + 1e-9 && *b < t1 - 1e-9).collect();
        let mid = inner.first().copied().unwrap_or(0.5 * (t0 + t1));
        let n = d.dof().min(robot.dof());
        JointFigures { robot, d, numbered, t0, t1, mid, inner, n, fits: report_fits && n == 3 }
    }

    /// The file name of figure `num`: the report's (`fig09-rest.svg`) or the motion's.
    fn file(&self, num: u32, rest: String) -> String {
        if self.numbered { format!("fig{num:02}-{rest}.svg") } else { format!("{}-{rest}.svg", self.d.name) }
    }

    fn number(&self, num: u32) -> Option<u32> {
        self.numbered.then_some(num)
    }

    fn unit(&self, j: usize, flag: &str) -> &'static str {
        unit(self.robot, j, flag)
    }

    /// A report curve over the whole span, sampled on each side of the mid via point (the
    /// second half just past it, where the report switches to its second polynomial).
    fn fitted(&self, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        let mut v = sample_fn(self.t0, self.mid, 100, &f);
        v.extend(sample_fn(self.mid, self.t1, 100, |t| f(t + 1e-12)));
        v
    }

    /// Figs. 9–11: the displacement of each joint over the whole motion.
    fn positions(&self) -> Vec<Figure> {
        let nth = |j: usize| ["first", "second", "third"].get(j).copied().unwrap_or("a");
        (0..self.n)
            .map(|j| {
                let sym = joint_symbol(self.robot, j);
                time_figure(
                    &self.file(9 + j as u32, format!("{sym}-position")),
                    self.number(9 + j as u32),
                    &format!("Displacement of the {} joint ({})", nth(j), symbol(&sym)),
                    &format!("{} against time along the motion, from the exact inverse kinematics (on the branch the scenario names).", symbol(&sym)),
                    &format!("{} ({})", symbol(&sym), self.unit(j, "q")),
                    self.d.series(Quantity::Q, j, self.t0, self.t1),
                    self.fits.then(|| self.fitted(|t| errata::report_fitted_positions(t)[j])),
                    &self.inner,
                )
            })
            .collect()
    }

    /// Figs. 12–17: the displacement of each joint over each half of the motion (the
    /// report's numbering only).
    fn halves(&self) -> Vec<Figure> {
        let mut out = Vec::new();
        for (half, (a, b), base) in [(0, (self.t0, self.mid), 12u32), (1, (self.mid, self.t1), 15)] {
            for j in 0..self.n {
                let sym = joint_symbol(self.robot, j);
                let which = if half == 0 { "first" } else { "second" };
                let fit = |t: f64| if half == 0 { t.min(1.0) } else { t.max(1.0 + 1e-12) };
                out.push(time_figure(
                    &format!("fig{:02}-{}-{which}-half.svg", base + j as u32, sym),
                    Some(base + j as u32),
                    &format!("Joint {} {which} half displacement ({})", j + 1, symbol(&sym)),
                    &format!("{} from t = {a} s to t = {b} s; dashed: the report's cubic fit (eqs. 38–43), which fits its own wrong inverse kinematics.", symbol(&sym)),
                    &format!("{} ({})", symbol(&sym), self.unit(j, "q")),
                    self.d.series(Quantity::Q, j, a, b),
                    self.fits.then(|| sample_fn(a, b, 100, |t| errata::report_fitted_positions(fit(t))[j])),
                    &[],
                ));
            }
        }
        out
    }

    /// Figs. 18–23, in the report's order: (18 acc 1, 19 vel 1), (20 acc 2, 21 vel 2),
    /// (22 vel 3, 23 acc 3).
    fn rates(&self) -> Vec<Figure> {
        let order: [(u32, usize, bool); 6] =
            [(18, 0, true), (19, 0, false), (20, 1, true), (21, 1, false), (22, 2, false), (23, 2, true)];
        let mut out = Vec::new();
        for (num, j, acc) in order {
            if j >= self.n {
                continue;
            }
            let sym = joint_symbol(self.robot, j);
            let (col, flag, word) =
                if acc { (Quantity::Qdd, "qdd", "Acceleration") } else { (Quantity::Qd, "qd", "Velocity") };
            let law = if acc {
                "q̈\u{a0}=\u{a0}J⁻¹(ẍ\u{a0}−\u{a0}J̇q̇)"
            } else {
                "q̇\u{a0}=\u{a0}J⁻¹ẋ"
            };
            out.push(time_figure(
                &self.file(num, format!("{sym}-{}", if acc { "acceleration" } else { "velocity" })),
                self.number(num),
                &format!("{word} of joint {} ({}) against time", j + 1, symbol(&sym)),
                &format!(
                    "Exact {} from {law} (rpr-kin's Jacobian J and its rate J̇){}",
                    word.to_lowercase(),
                    if self.fits { "; dashed: the report's differentiated polynomial fit." } else { "." }
                ),
                &format!("{} ({})", rate(&sym, if acc { 2 } else { 1 }), typeset::unit(self.unit(j, flag))),
                self.d.series(col, j, self.t0, self.t1),
                self.fits.then(|| {
                    self.fitted(|t| {
                        let (v, a) = errata::report_fitted_rates(t);
                        if acc { a[j] } else { v[j] }
                    })
                }),
                &self.inner,
            ));
        }
        out
    }

    /// Figs. 24–26: the torque (force) of each joint with its effort limits and peak, and
    /// the report's printed model dashed beside it.
    fn torques(&self) -> Vec<Figure> {
        (0..self.n).map(|j| self.torque(j)).collect()
    }

    fn torque(&self, j: usize) -> Figure {
        let (robot, d) = (self.robot, self.d);
        let sym = joint_symbol(robot, j);
        let u = self.unit(j, "tau");
        let pu = typeset::unit(u);
        let effort = robot.joint(j).limits.effort;
        let peak = d.peak(Quantity::Tau, j);
        let mut p = Plot::new(
            format!("{} at joint {} ({})", if u == "N" { "Force" } else { "Torque" }, j + 1, symbol(&sym)),
            "t (s)",
            format!("\u{3c4}{} ({pu})", arm::subscript(&(j + 1).to_string())),
        )
        .series(
            Series::new(tau_legend(robot), d.series(Quantity::Tau, j, self.t0, self.t1)).color("#0072B2"),
        );
        let params = errata::Params::of(robot).filter(|_| self.fits);
        if let Some(params) = &params {
            let v = self.fitted(|t| errata::report_torque(params, t)[j]);
            p = p.series(Series::new("ME-452 report (its M, V, G and fits)", v).color("#D55E00").dashed());
        }
        if effort.is_finite() {
            p = p.hline(effort, format!("effort limit +{effort} {pu}"), "#C00000").hline(
                -effort,
                format!("effort limit \u{2212}{effort} {pu}"),
                "#C00000",
            );
        }
        p.shapes.push(Shape::Dot { at: (peak.t, peak.value), r: 4.0, color: "#333".into() });
        p.shapes.push(label(
            (peak.t, peak.value),
            format!("peak {:.3} {pu} at t = {:.2} s", peak.value, peak.t),
            "#333",
        ));
        for &b in &self.inner {
            p.vlines.push((b, "via point".into()));
        }
        Figure::new(
            &self.file(24 + j as u32, format!("{sym}-torque")),
            self.number(24 + j as u32),
            &p,
            format!(
                "{} effort along the motion; peak |τ| {:.4} {u} at t = {} s against the limit {effort} {u}.{}",
                symbol(&sym),
                peak.value.abs(),
                peak.t,
                if params.is_some() { " Dashed: what the ME-452 report's printed model gives." } else { "" }
            ),
        )
    }
}

/// An animated SVG of the arm along a motion (SMIL; plays in any browser, no script): up
/// to [`ANIMATION_FRAMES`] poses placed at their times, the ground under the base, a time
/// readout and a progress bar. It plays in real time, or over 1 s for a shorter motion.
pub fn animation_figure(file: &str, robot: &Robot, d: &MotionData) -> Result<Figure> {
    let mut p = xy_plot(&format!("Animation: {}", d.title));
    let frames = ANIMATION_FRAMES.min(d.len().max(1));
    let idx = d.snapshot_indices(frames);
    let mut anim_frames = Vec::with_capacity(idx.len());
    for &i in &idx {
        anim_frames.push(arm::anim_frame(robot, &d.q[i])?);
    }
    let (t0, t1) = d.span();
    let duration = (t1 - t0).max(1.0);
    p.animation = Some(Animation {
        duration,
        frames: anim_frames,
        times: idx.iter().map(|&i| d.t[i]).collect(),
        color: "#0072B2".into(),
    });
    p.series.push(Series::new("tool path", d.path()).color("#999999").dashed());
    let pace = if t1 - t0 < 1.0 { format!(", slowed to play over {} s", duration) } else { String::new() };
    Ok(Figure::new(
        file,
        None,
        &p,
        format!(
            "The arm along \"{}\", {} s{pace}, looping; the readout below the axes gives the motion's time and the bar its progress.",
            d.title,
            crate::output::fmt_num(t1 - t0)
        ),
    ))
}

/// Fig. 4: the arm at both IK solutions of (1.5, 2.0, π/2), beside the report's Table 3.
pub fn ik_figure(robot: &Robot, target: [f64; 3]) -> Result<Figure> {
    let mut p = xy_plot("Inverse kinematics of (1.5, 2.0, π/2): both branches");
    let ws = rpr_kin::KinData::new(robot);
    let sols = rpr_kin::ik_closed_form(robot, &ws, rpr_kin::PlanarPose::new(target[0], target[1], target[2]))
        .map_err(crate::commands::ik::kin_err)?;
    let colors = ["#0072B2", "#009E73"];
    for (s, c) in sols.iter().zip(colors) {
        add_arm(&mut p, robot, &s.q, &ArmStyle { color: c.into(), ..ArmStyle::default() })?;
        let g = arm::geometry(robot, &s.q)?;
        // A joint outside its limits makes the branch unreachable for the real arm.
        let outside: Vec<String> = (0..robot.dof())
            .filter(|&j| {
                let l = &robot.joint(j).limits;
                s.q[j] < l.lower || s.q[j] > l.upper
            })
            .map(|j| symbol(&robot.joint(j).name))
            .collect();
        let name = s.branch.name().replace("d2", "d\u{2082}").replace('-', "\u{2212}");
        let note = if outside.is_empty() {
            String::new()
        } else {
            format!(" \u{2014} {} outside the joint limits", outside.join(", "))
        };
        // Label each branch at its prismatic sleeve (the wrist point is shared by both).
        let at = g.joints.get(1).map(|j| j.0).unwrap_or(g.chain[g.chain.len() / 2]);
        p.shapes.push(label((at.x, at.y), format!("branch {name}{note}"), c));
        p.legend_extra.push(LegendEntry {
            name: format!("branch {name}: q = ({:.4}, {:.4}, {:.4})", s.q[0], s.q[1], s.q[2]),
            color: c.into(),
            swatch: Swatch::Line,
        });
    }
    if errata::Params::of(robot).is_some() && robot.dof() == 3 {
        let table3 = errata::TABLE3;
        add_arm(
            &mut p,
            robot,
            &table3,
            &ArmStyle { color: "#D55E00".into(), width: 3.0, opacity: 0.6, ..ArmStyle::default() },
        )?;
        let g = arm::geometry(robot, &table3)?;
        p.shapes.push(label(
            (g.tool.x, g.tool.y),
            format!("report's Table 3 reaches ({:.4}, {:.4})", g.tool.x, g.tool.y),
            "#D55E00",
        ));
        p.legend_extra.push(LegendEntry {
            name: format!("report's Table 3: q = ({}, {}, {})", table3[0], table3[1], table3[2]),
            color: "#D55E00".into(),
            swatch: Swatch::Line,
        });
    }
    p.series.push(Series::new("target (1.5, 2.0)", vec![(target[0], target[1])]).color("#000000").markers());
    Ok(Figure::new(
        "fig04-ik-both-branches.svg",
        Some(4),
        &p,
        "Both closed-form branches reach the target exactly; the report's Table 3 (orange, thin) misses it by 0.30 m in x and 0.52 m in y.",
    ))
}

/// An energy plot of a simulation: the arm released at `q0` at rest with tau = 0 (RK4,
/// 1 ms), kinetic, potential and total energy against time. Joint limits stop the run
/// early (the figure then ends there); the caption gives the total-energy drift.
pub fn energy_figure(robot: &Robot, q0: &[f64], t_end: f64) -> Result<Figure> {
    let n = robot.dof();
    let qd0 = vec![0.0; n];
    let mut options = rpr_dyn::SimOptions { t_end, limits: rpr_dyn::LimitPolicy::Stop, record_every: 10 };
    let integrator = rpr_dyn::Integrator::Rk4 { dt: 1e-3 };
    let free = |_t: f64, _q: &[f64], _qd: &[f64], out: &mut [f64]| out.iter_mut().for_each(|x| *x = 0.0);
    // Shorten the run until it stays within the joint limits.
    let sim = loop {
        match rpr_dyn::simulate(robot, q0, &qd0, free, &integrator, &options) {
            Ok(s) => break s,
            Err(e) if options.t_end > 0.05 => {
                let _ = e;
                options.t_end *= 0.5;
            }
            Err(e) => return Err(crate::commands::dynamics::dyn_err(e)),
        }
    };
    let pts = |f: &dyn Fn(&rpr_dyn::Energy) -> f64| {
        sim.samples.iter().map(|s| (s.t, f(&s.energy))).collect::<Vec<_>>()
    };
    let e0 = sim.samples.first().map(|s| s.energy.total).unwrap_or(0.0);
    let drift = sim.samples.iter().map(|s| (s.energy.total - e0).abs()).fold(0.0, f64::max);
    let p = Plot::new(
        format!("Energy of a free motion (τ = 0), RK4 at 1 ms, {} s", options.t_end),
        "t (s)",
        "energy (J)",
    )
    .series(Series::new("kinetic", pts(&|e| e.kinetic)).color("#D55E00"))
    .series(Series::new("potential", pts(&|e| e.potential)).color("#009E73"))
    .series(Series::new("total", pts(&|e| e.total)).color("#0072B2"));
    Ok(Figure::new(
        "fig28-energy.svg",
        None,
        &p,
        format!(
            "The arm released at rest from the pick-and-place start pose with no torque: energy moves between kinetic and potential while the total stays constant (largest drift {drift:.2e} J over {} s, {} steps).",
            options.t_end, sim.steps
        ),
    ))
}

/// The legend of rpr's torque curve: RNEA at the trajectory's exact rates, and, for a robot
/// file with armature or friction, which of them are in it (the report's own curve has none).
fn tau_legend(robot: &rpr_dh::Robot) -> String {
    let drive = rpr_sym::model::DriveTerms::of(robot);
    if drive.any() {
        format!("\u{3c4} (RNEA, exact q\u{307} and q\u{308}, with the joints' {})", drive.names())
    } else {
        "\u{3c4} (RNEA, exact q\u{307} and q\u{308})".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::tau_legend;

    #[test]
    fn the_torque_legend_says_when_drive_terms_are_in_it() {
        let arm = rpr_dh::Robot::report_arm();
        assert!(!tau_legend(&arm).contains("friction"));
        let mut joints = arm.joints().to_vec();
        joints[2] = joints[2].clone().with_friction(rpr_dh::Friction::new(0.5, 0.0));
        let with = arm.with_joints(joints).unwrap();
        assert!(tau_legend(&with).ends_with("with the joints' viscous friction)"), "{}", tau_legend(&with));
    }
}
