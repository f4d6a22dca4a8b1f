//! The benchmarked arms (configs/ur5.toml and configs/panda.toml, imported from
//! example-robot-data's URDFs) and their pre-generated random states, shared by
//! rpr-dyn's and rpr-kin's `robots` benches (included with `#[path]`).

use rpr_dh::Robot;

/// States per robot, cycled one per call (as the report arm's benches do).
pub const STATES: usize = 1024;

/// (bench name, robot file text): the `robots/<name>/...` bench ids.
pub const ROBOTS: [(&str, &str); 2] = [
    ("ur5", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/ur5.toml"))),
    ("panda", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/panda.toml"))),
];

/// The robot of one [`ROBOTS`] entry.
pub fn robot(name: &str, text: &str) -> Robot {
    Robot::from_toml_str_named(text, &format!("configs/{name}.toml"))
        .expect("the benchmarked robot file loads")
}

/// `STATES` random states within the robot's limits, joint vectors back to back
/// (`dof` entries per state): q uniform in [lower, upper] (±pi where unbounded), qd
/// uniform in ±velocity limit (±2 where unbounded), qdd uniform in ±5.
pub struct States {
    pub dof: usize,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

impl States {
    pub fn new(robot: &Robot, seed: u64) -> States {
        let mut rng = rpr_dh::rng::SplitMix64::new(seed);
        let mut unit = move || rng.unit();
        let dof = robot.dof();
        let (mut q, mut qd, mut qdd) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..STATES {
            for j in robot.joints() {
                let l = &j.limits;
                let (lo, hi) = if l.lower.is_finite() && l.upper.is_finite() {
                    (l.lower, l.upper)
                } else {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                };
                let v = if l.velocity.is_finite() { l.velocity } else { 2.0 };
                q.push(lo + (hi - lo) * unit());
                qd.push(v * (2.0 * unit() - 1.0));
                qdd.push(5.0 * (2.0 * unit() - 1.0));
            }
        }
        States { dof, q, qd, qdd }
    }

    /// Joint vectors of state `i`: (q, qd, qdd).
    #[inline(always)]
    pub fn get(&self, i: usize) -> (&[f64], &[f64], &[f64]) {
        let r = i * self.dof..(i + 1) * self.dof;
        (&self.q[r.clone()], &self.qd[r.clone()], &self.qdd[r])
    }
}
