//! The scenario loader on arbitrary text (robot paths resolve against a directory with no
//! files, so only the built-in arm loads): an error or a scenario, never a panic. A scenario
//! that loads is sampled (with a small cap) and every sample must be finite.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let base = std::path::Path::new("/nonexistent-rpr-fuzz-dir");
    if let Ok(s) = rpr_traj::Scenario::from_toml_str_named(text, "fuzz.toml", base) {
        let (t0, t1) = (s.trajectory.motion.start(), s.trajectory.motion.end());
        assert!(t0.is_finite() && t1.is_finite() && t1 > t0);
        if let Ok(mut ev) = rpr_traj::JointEvaluator::new(&s.robot, &s.trajectory) {
            for t in [t0, 0.5 * (t0 + t1), t1] {
                if let Ok(p) = ev.eval(t, None) {
                    let all = p.q.iter().chain(&p.qd).chain(&p.qdd).chain(&p.tau);
                    assert!(all.into_iter().all(|v| v.is_finite()), "{p:?}");
                }
            }
        }
    }
});
