//! `Kinematics::advance` (issue #24: the heading's chain of Euler steps first, the sines and
//! cosines after it, vectorised and inlined, AVX where the CPU has it) gives the bits of the plain
//! Euler loop as chapter IV prints it, step by step with `libm`'s sincos, on random moves of
//! every model and setting: on this CPU's path and on the baseline one (a CPU without AVX). The
//! tracked and steered models' moves in lanes (`Kinematics::advance_each`, eight moves at once)
//! give `advance`'s bits, four lanes to an instruction and two.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use swarmsearch_core::common::moves::Move;
use swarmsearch_core::common::kinematics::{wrap, KinModel, Kinematics, Pose, STEPS};
use swarmsearch_core::common::lanes::{euler::Steps, LANES};
use swarmsearch_core::common::math;

/// The loop as written: measured heading, rate command, response, then X += u cos(psi) h,
/// Y += u sin(psi) h, psi += r h.
fn plain(k: &Kinematics, p: Pose, psi_com: f64, err: f64, u_com: f64, dt: f64) -> Pose {
    let h = dt / STEPS as f64;
    let mut q = p;
    for _ in 0..STEPS {
        let r_com = k.rate_command(psi_com, q.psi + err);
        let (u, r) = k.response(u_com, r_com);
        let (s, c) = math::sin_cos(q.psi);
        q.x += u * c * h;
        q.y += u * s * h;
        q.psi = wrap(q.psi + r * h);
    }
    q
}

struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<T: Copy>(&mut self, v: &[T]) -> T {
        v[(self.unit() * v.len() as f64) as usize % v.len()]
    }
}

fn bits(p: Pose) -> [u64; 3] {
    [p.x.to_bits(), p.y.to_bits(), p.psi.to_bits()]
}

#[test]
fn advance_has_the_plain_loops_bits() {
    let mut g = Rng(0x2545_f491_4f6c_dd1d);
    let mut settled = 0;
    for case in 0..300_000 {
        let model = if case % 2 == 0 { KinModel::Tracked } else { KinModel::Steered };
        let k = Kinematics {
            model,
            k: g.pick(&[1.0, 1.0, 0.5, 4.0, 8.0]),
            max_rate: g.pick(&[45.0f64, 5.0, 90.0, 360.0]).to_radians(),
            track_width: g.pick(&[0.3, 0.5, 1.0]),
            slip: g.pick(&[0.0, 0.0, 0.2]),
            wheelbase: g.pick(&[0.4, 0.6]),
            max_steer: g.pick(&[30.0f64, 5.0, 45.0]).to_radians(),
        };
        let psi_com = g.unit() * TAU;
        // headings as the lane keeps them ((-pi, pi], [0, 2 pi) from an angle), the command
        // itself (settled), libm's own cases (near pi / 2 and pi, tiny) and, for the loop's
        // general path, headings beyond (-2 pi, 2 pi)
        let psi = match case % 7 {
            0 => wrap(psi_com),
            1 => g.pick(&[FRAC_PI_2, -FRAC_PI_2, PI, -PI + 1e-12, 1e-9, -1e-9, 0.0, 7.0, -7.5, 20.0]),
            2 => g.unit() * TAU,
            _ => PI - g.unit() * TAU,
        };
        let err = if g.unit() < 0.5 { 0.0 } else { (g.unit() - 0.5) * 0.2 };
        let any = g.unit() * 2.0;
        let u_com = g.pick(&[0.3048, 0.5, 1.5, any, 0.0]);
        let any = g.unit() * 2.0;
        let dt = g.pick(&[1.0, 1.0, 0.5, any]);
        let p = Pose { x: (g.unit() - 0.5) * 2e3, y: g.unit() * 50.0, psi };
        let want = plain(&k, p, psi_com, err, u_com, dt);
        if want.psi == psi {
            settled += 1;
        }
        for (path, got) in [("this CPU's", k.advance(p, psi_com, err, u_com, dt)), ("the baseline", k.advance_baseline(p, psi_com, err, u_com, dt))] {
            assert_eq!(bits(got), bits(want), "{path} advance of {p:?} toward {psi_com} (error {err}, speed {u_com}, {dt} s) with {k:?}: {got:?}, plainly {want:?}");
        }
    }
    assert!(settled > 1000, "the settled path was tried {settled} times");
}

#[test]
fn moves_in_lanes_are_advances() {
    let mut g = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut moves_in_lanes, mut left, mut settled, mut steered) = (0, 0, 0, 0);
    let mut steps = Steps::default();
    for case in 0..40_000 {
        // one model's constants for a batch, as for a replication's fleet
        let k = Kinematics {
            model: if case % 2 == 0 { KinModel::Tracked } else { KinModel::Steered },
            k: g.pick(&[1.0, 1.0, 0.5, 4.0, 8.0]),
            max_rate: g.pick(&[45.0f64, 5.0, 90.0, 360.0]).to_radians(),
            track_width: g.pick(&[0.3, 0.5, 1.0, 1e-3]),
            slip: g.pick(&[0.0, 0.0, 0.2]),
            wheelbase: g.pick(&[0.3, 0.4, 0.6, 5.0]),
            max_steer: g.pick(&[30.0f64, 5.0, 45.0, 38.6]).to_radians(),
        };
        let mut moves = [Move::default(); LANES];
        let mut poses = [Pose { x: 0.0, y: 0.0, psi: 0.0 }; LANES];
        for (lane, (m, p)) in moves.iter_mut().zip(poses.iter_mut()).enumerate() {
            let psi_com = match case % 5 {
                0 => g.pick(&[0.0, -0.0, PI, FRAC_PI_2]),
                _ => g.unit() * TAU,
            };
            // headings as the lane keeps them, the command itself (settled), zero and both
            // signs of it, beyond (-2 pi, 2 pi), and near the command by an ulp or so
            let psi = match (case + lane) % 9 {
                0 => wrap(psi_com),
                1 => g.pick(&[FRAC_PI_2, -FRAC_PI_2, PI, -PI + 1e-12, 1e-9, -1e-9, 0.0, -0.0, 7.0, -7.5, 20.0]),
                2 => g.unit() * TAU,
                3 => wrap(psi_com) + g.pick(&[1e-15, -1e-15, 4e-16, 1e-12, -3e-10]),
                _ => PI - g.unit() * TAU,
            };
            let any = (g.unit() - 0.5) * 0.2;
            let err = g.pick(&[0.0, 0.0, -0.0, any]);
            let any = g.unit() * 2.0;
            let u_com = g.pick(&[0.3048, 0.5, 1.5, any, 0.0]);
            let any = g.unit() * 2.0;
            let dt = g.pick(&[1.0, 1.0, 0.5, any]);
            *p = Pose { x: (g.unit() - 0.5) * 2e3, y: g.unit() * 50.0, psi };
            *m = Move { x: p.x, y: p.y, psi, psi_com, err, u_com, dt };
        }
        let wide = k.advance_each(&moves, &mut steps);
        for (path, ends) in [("four lanes", wide), ("two lanes", k.advance_each_in_pairs(&moves))] {
            let Some(ends) = ends else { continue };
            for ((m, p), end) in moves.iter().zip(&poses).zip(&ends) {
                let want = k.advance(*p, m.psi_com, m.err, m.u_com, m.dt);
                let Some(got) = *end else {
                    left += 1;
                    continue;
                };
                moves_in_lanes += 1;
                steered += usize::from(k.model == KinModel::Steered);
                if want.psi == m.psi {
                    settled += 1;
                }
                assert_eq!(bits(got), bits(want), "{path}: {m:?} from {p:?} with {k:?}: {got:?}, advance {want:?}");
            }
        }
    }
    // most moves are on the lanes' path; the rest (zero headings, wraps beyond) are left to advance
    assert!(moves_in_lanes > 300_000 && steered > 100_000 && left > 10_000 && settled > 3_000, "{moves_in_lanes} in lanes ({steered} steered), {left} left, {settled} settled");
}
