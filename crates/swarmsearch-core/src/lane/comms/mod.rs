//! Who can hear whom (issue #25 [comms]): what the fleet knows (the rocks claimed or mapped,
//! under `obstacles.shared_map`; the TO calls, under `targets.memory = "fleet"`) becomes each
//! vehicle's own view. At each exchange, vehicles linked by a chain of pairs closer than
//! `comms.range_m` (multi-hop: connected components) merge their views; each pair's exchange is
//! lost with `comms.loss_p`, from its own stream. With `comms.period_s = 0` an exchange ends
//! every second and a vehicle's news reaches the vehicles of its component at once (as the
//! shared board's does); with `period_s > 0` it stays its own until the next exchange. A
//! station at `comms.station_m` hears the components of which a vehicle is within
//! `comms.station_range_m`: it listens and never relays, and a threat counts as identified
//! when it learns of it. Source: MOOS-IvP's uFldNodeComms (messages limited by range, default
//! 100 m; the MOOS-IvP tools documentation, IvPTools.UFldNodeComms), here without its rate
//! and length limits.
//!
//! This file knows positions and views only: the engines hand it the fleet's positions after
//! a second (`exchange`), the vehicles tell it their news (through `lane::world::World`).

pub mod recovery;
pub mod spec;

use crate::common::bits::{has_bit, set_bit};
use crate::common::rng::Stream;
use spec::CommsSpec;

/// Key of the stream of lost exchanges (its own: the others draw as they always drew).
pub const COMMS: u64 = 0x0C0B_B5C0_4E25_0025;

/// A rock's state in a view: 0 unknown; a claim (odd) or its release (even, > 0), stamped by
/// the news counter so that the latest wins a merge; `MAPPED`, final.
const MAPPED: u32 = u32::MAX;

/// The communication rules (none: today's shared board).
#[derive(Debug, Clone)]
pub struct CommsRules {
    pub range: f64,
    pub period_s: u32,
    pub loss_p: f64,
    pub station: (f64, f64),
    /// The station's range (infinite: it hears every call at once, today's identification).
    pub station_range: f64,
    /// Whether the views hold the rocks (obstacles.shared_map) and the TO calls (targets.memory
    /// = "fleet", or a limited station, which must hear of them).
    pub rocks: bool,
    pub targets: bool,
}

impl CommsRules {
    /// The rules of `spec` (None when communication is not limited); `release`: the release points.
    pub fn new(spec: &CommsSpec, release: &[(f64, f64)], shared_map: bool, fleet_memory: bool) -> Option<CommsRules> {
        if !spec.limited() {
            return None;
        }
        let n = release.len().max(1) as f64;
        let centroid = (release.iter().map(|p| p.0).sum::<f64>() / n, release.iter().map(|p| p.1).sum::<f64>() / n);
        Some(CommsRules {
            range: spec.range_m,
            period_s: spec.period_s,
            loss_p: spec.loss_p,
            station: spec.station_m.map_or(centroid, |s| (s[0], s[1])),
            station_range: spec.station_range_m,
            rocks: shared_map,
            targets: fleet_memory || spec.station_limited(),
        })
    }

    /// Whether an exchange ends second `t` (t = 0: before the first).
    #[inline]
    pub fn due(&self, t: u32) -> bool {
        self.period_s == 0 || t.is_multiple_of(self.period_s)
    }
}

/// One replication's views: each vehicle's, the station's, and the components of the last
/// exchange.
#[derive(Debug, Clone)]
pub struct Net {
    rules: CommsRules,
    n: usize,
    /// Words of a target view (0: targets not shared).
    tw: usize,
    /// Rocks of a rock view (0: rocks not shared).
    nr: usize,
    targets: Vec<u64>,
    rocks: Vec<u32>,
    /// The news counter (rock stamps).
    news: u32,
    /// Each vehicle's view's id: equal ids, equal views (a merge or a shared write gives a fresh one).
    view: Vec<u32>,
    next_view: u32,
    /// The components of the last exchange: each vehicle's root (its component's lowest rank),
    /// and, by root, whether the station hears it and whether its members' views differ.
    group: Vec<u32>,
    heard: Vec<bool>,
    mixed: Vec<bool>,
    /// The station's view of the TO calls, and which targets are threats.
    station: Vec<u64>,
    threats: Vec<u64>,
    rng: Stream,
    /// Scratch: union-find parents, the vehicles ordered by y, the positions.
    parent: Vec<u32>,
    order: Vec<u32>,
    pos: Vec<(f64, f64)>,
}

impl Net {
    /// Views for `n` vehicles, targets whose threats are `threat`, `n_rocks` rocks; the stream
    /// of lost exchanges forked from the replication's.
    pub fn new(rules: &CommsRules, n: usize, threat: &[bool], n_rocks: usize, rng: &Stream) -> Net {
        let tw = if rules.targets { threat.len().div_ceil(64) } else { 0 };
        let nr = if rules.rocks { n_rocks } else { 0 };
        let mut threats = vec![0; threat.len().div_ceil(64)];
        for (i, _) in threat.iter().enumerate().filter(|(_, t)| **t) {
            set_bit(&mut threats, i as u32);
        }
        Net {
            rules: rules.clone(),
            n,
            tw,
            nr,
            targets: vec![0; n * tw],
            rocks: vec![0; n * nr],
            news: 0,
            view: vec![0; n],
            next_view: 1,
            group: (0..n as u32).collect(),
            heard: vec![false; n],
            mixed: vec![false; n],
            station: vec![0; threat.len().div_ceil(64)],
            threats,
            rng: rng.fork(COMMS),
            parent: vec![0; n],
            order: (0..n as u32).collect(),
            pos: Vec::with_capacity(n),
        }
    }

    pub fn rules(&self) -> &CommsRules {
        &self.rules
    }

    /// The TO calls vehicle `id` knows of.
    #[inline]
    pub fn targets_of(&self, id: u32) -> &[u64] {
        let i = id as usize * self.tw;
        &self.targets[i..i + self.tw]
    }

    /// Whether vehicle `id` knows rock `rock` (claimed or mapped: what the shared map holds).
    #[inline]
    pub fn knows_rock(&self, id: u32, rock: u32) -> bool {
        self.nr > 0 && self.rocks[id as usize * self.nr + rock as usize] & 1 == 1
    }

    /// Whether the views hold the rocks.
    pub fn shares_rocks(&self) -> bool {
        self.nr > 0
    }

    /// Each vehicle that hears `id`'s news now (its component, period 0; or itself), and a
    /// fresh view id for them.
    fn tell(&mut self, id: u32, mut f: impl FnMut(&mut Net, usize)) {
        let v = self.fresh_view();
        if self.rules.period_s > 0 {
            f(self, id as usize);
            self.view[id as usize] = v;
            return;
        }
        let root = self.group[id as usize];
        for m in 0..self.n {
            if self.group[m] == root {
                f(self, m);
                self.view[m] = v;
            }
        }
    }

    fn fresh_view(&mut self) -> u32 {
        self.next_view += 1;
        self.next_view
    }

    /// Vehicle `id` called target `t` TO; `credit` is told each threat the station learns of.
    pub fn call_to(&mut self, id: u32, t: u32, credit: &mut impl FnMut(u32)) {
        if self.tw == 0 {
            return;
        }
        self.tell(id, |net, m| set_bit(&mut net.targets[m * net.tw..(m + 1) * net.tw], t));
        // news in a component the station hears reaches it at once (period 0)
        if self.rules.period_s == 0 && self.heard[self.group[id as usize] as usize] && !has_bit(&self.station, t) {
            set_bit(&mut self.station, t);
            if has_bit(&self.threats, t) {
                credit(t);
            }
        }
    }

    /// Vehicle `id` claimed rock `rock` (began to map it).
    pub fn claim(&mut self, id: u32, rock: u32) {
        self.rock_news(id, rock, true);
    }

    /// Vehicle `id` gave up mapping rock `rock`: its claim released (unless it knows it mapped).
    pub fn release(&mut self, id: u32, rock: u32) {
        if self.nr > 0 && self.rocks[id as usize * self.nr + rock as usize] != MAPPED {
            self.rock_news(id, rock, false);
        }
    }

    /// Vehicle `id` mapped rock `rock`.
    pub fn mapped(&mut self, id: u32, rock: u32) {
        if self.nr > 0 {
            self.tell(id, |net, m| net.rocks[m * net.nr + rock as usize] = MAPPED);
        }
    }

    fn rock_news(&mut self, id: u32, rock: u32, claimed: bool) {
        if self.nr == 0 {
            return;
        }
        self.news += 1;
        let state = (self.news << 1) | u32::from(claimed);
        self.tell(id, |net, m| {
            let s = &mut net.rocks[m * net.nr + rock as usize];
            *s = (*s).max(state);
        });
    }

    /// The exchange that ends a second, the fleet at `pos`: links, components, merged views,
    /// what the station hears; `credit` is told each threat the station learns of.
    pub fn exchange(&mut self, pos: impl Iterator<Item = (f64, f64)>, credit: &mut impl FnMut(u32)) {
        let mut at = std::mem::take(&mut self.pos);
        at.clear();
        at.extend(pos);
        debug_assert_eq!(at.len(), self.n);
        self.link(&at);
        self.components();
        self.merge();
        self.hear(&at, credit);
        self.pos = at;
    }

    /// Union the pairs closer than the range whose exchange is not lost (pairs in order of y).
    fn link(&mut self, pos: &[(f64, f64)]) {
        for (i, p) in self.parent.iter_mut().enumerate() {
            *p = i as u32;
        }
        let r = self.rules.range;
        if r <= 0.0 {
            return;
        }
        // insertion sort: the order of the last exchange is nearly right
        let order = &mut self.order;
        for k in 1..order.len() {
            let mut j = k;
            while j > 0 && after(pos, order[j - 1], order[j]) {
                order.swap(j - 1, j);
                j -= 1;
            }
        }
        let r2 = r * r;
        for a in 0..self.n {
            let i = self.order[a] as usize;
            for b in a + 1..self.n {
                let j = self.order[b] as usize;
                let dy = pos[j].1 - pos[i].1;
                if dy >= r {
                    break;
                }
                let dx = pos[j].0 - pos[i].0;
                if dx * dx + dy * dy >= r2 {
                    continue;
                }
                if self.rules.loss_p > 0.0 && self.rng.chance(self.rules.loss_p) {
                    continue;
                }
                let (ri, rj) = (find(&mut self.parent, i as u32), find(&mut self.parent, j as u32));
                if ri != rj {
                    self.parent[ri.max(rj) as usize] = ri.min(rj);
                }
            }
        }
    }

    /// The components: each vehicle's root, the lowest rank of its component.
    fn components(&mut self) {
        for i in 0..self.n {
            self.group[i] = find(&mut self.parent, i as u32);
        }
        self.heard.fill(false);
    }

    /// Each component's members take the union of their views (the latest state of each rock):
    /// gathered into the root's view, then copied back, where the members' views differ.
    fn merge(&mut self) {
        self.mixed.fill(false);
        let mut any = false;
        for i in 0..self.n {
            let r = self.group[i] as usize;
            if self.view[i] != self.view[r] {
                self.mixed[r] = true;
                any = true;
            }
        }
        if !any {
            return;
        }
        let (tw, nr) = (self.tw, self.nr);
        for i in 0..self.n {
            let r = self.group[i] as usize;
            if r != i && self.mixed[r] {
                for w in 0..tw {
                    self.targets[r * tw + w] |= self.targets[i * tw + w];
                }
                for k in 0..nr {
                    self.rocks[r * nr + k] = self.rocks[r * nr + k].max(self.rocks[i * nr + k]);
                }
            }
        }
        for r in 0..self.n {
            if self.mixed[r] {
                let v = self.fresh_view();
                self.view[r] = v;
            }
        }
        for i in 0..self.n {
            let r = self.group[i] as usize;
            if r != i && self.mixed[r] {
                self.targets.copy_within(r * tw..(r + 1) * tw, i * tw);
                self.rocks.copy_within(r * nr..(r + 1) * nr, i * nr);
                self.view[i] = self.view[r];
            }
        }
    }

    /// The station hears each component with a member within its range (each link lost with
    /// loss_p); an unlimited station hears every call at once instead (the board's rule).
    fn hear(&mut self, pos: &[(f64, f64)], credit: &mut impl FnMut(u32)) {
        if !self.rules.station_range.is_finite() {
            return;
        }
        for (i, &p) in pos.iter().enumerate() {
            let g = self.group[i] as usize;
            if self.heard[g] || !self.station_hears(p) {
                continue;
            }
            self.heard[g] = true;
            for w in 0..self.tw {
                let new = self.targets[i * self.tw + w] & !self.station[w];
                self.station[w] |= new;
                let mut bits = new & self.threats[w];
                while bits != 0 {
                    credit((w * 64) as u32 + bits.trailing_zeros());
                    bits &= bits - 1;
                }
            }
        }
    }
}

/// Whether vehicle `a` sorts after `b`: by y, along the lane, its long side (ties: by rank, so
/// the order is the same on every run).
#[inline]
fn after(pos: &[(f64, f64)], a: u32, b: u32) -> bool {
    let (ya, yb) = (pos[a as usize].1, pos[b as usize].1);
    ya > yb || (ya == yb && a > b)
}

/// Union-find's root, with path halving.
fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let p = parent[parent[i as usize] as usize];
        parent[i as usize] = p;
        i = p;
    }
    i
}

/// Where vehicle `i`'s silent radio (failed, or swept out of the lane) is put for an exchange:
/// 1e9 m apart from every other and from the lane, a hundred times the longest range allowed.
pub fn out_of_range(i: usize) -> (f64, f64) {
    (0.0, -1e9 * (i as f64 + 2.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_silent_radio_relays_nothing() {
        // 0 - 1 - 2 a chain at 10 m range; with 1 silent, 0 and 2 are apart and 1 hears nothing
        let mut net = Net::new(&rules(10.0, 0, 0.0, f64::INFINITY), 3, &[true; 3], 0, &Stream::new(1, 0));
        net.exchange([(0.0, 0.0), out_of_range(1), (16.0, 0.0)].into_iter(), &mut |_| {});
        net.call_to(0, 2, &mut |_| {});
        assert!(has_bit(net.targets_of(0), 2) && !has_bit(net.targets_of(1), 2) && !has_bit(net.targets_of(2), 2));
        // back in the chain, the news flows to both
        net.exchange([(0.0, 0.0), (8.0, 0.0), (16.0, 0.0)].into_iter(), &mut |_| {});
        assert!((0..3).all(|v| has_bit(net.targets_of(v), 2)));
    }

    pub(super) fn rules(range: f64, period_s: u32, loss_p: f64, station_range: f64) -> CommsRules {
        CommsRules { range, period_s, loss_p, station: (0.0, 0.0), station_range, rocks: true, targets: true }
    }

    #[test]
    fn news_travels_along_a_chain_of_links() {
        // 0 - 1 - 2 linked in a chain by a 10 m range (8 m apart), 3 alone 30 m further
        let pos = [(0.0, 0.0), (8.0, 0.0), (16.0, 0.0), (46.0, 0.0)];
        let mut net = Net::new(&rules(10.0, 0, 0.0, f64::INFINITY), 4, &[true; 3], 2, &Stream::new(1, 0));
        net.exchange(pos.iter().copied(), &mut |_| {});
        net.call_to(0, 1, &mut |_| {});
        net.claim(2, 1);
        // period 0: at once to the component, two hops away included, and to no one else
        assert!((0..3).all(|v| has_bit(net.targets_of(v), 1) && net.knows_rock(v, 1)));
        assert!(!has_bit(net.targets_of(3), 1) && !net.knows_rock(3, 1));
        // the release, later news, wins; a mapped rock stays known
        net.release(2, 1);
        assert!((0..3).all(|v| !net.knows_rock(v, 1)));
        net.mapped(0, 0);
        net.release(1, 0);
        assert!(net.knows_rock(1, 0));
        // vehicle 3 comes within range of 2: the views merge at the next exchange
        let moved = [(0.0, 0.0), (8.0, 0.0), (16.0, 0.0), (25.0, 0.0)];
        net.exchange(moved.iter().copied(), &mut |_| {});
        assert!(has_bit(net.targets_of(3), 1) && net.knows_rock(3, 0) && !net.knows_rock(3, 1));
    }

    #[test]
    fn with_a_period_news_waits_for_the_exchange_and_lost_links_cut_the_chain() {
        let pos = [(0.0, 0.0), (8.0, 0.0)];
        let mut net = Net::new(&rules(10.0, 5, 0.0, f64::INFINITY), 2, &[true], 0, &Stream::new(1, 0));
        net.exchange(pos.iter().copied(), &mut |_| {});
        net.call_to(0, 0, &mut |_| {});
        assert!(!has_bit(net.targets_of(1), 0));
        assert!(!net.rules().due(4) && net.rules().due(5));
        net.exchange(pos.iter().copied(), &mut |_| {});
        assert!(has_bit(net.targets_of(1), 0));
        // every exchange lost: nothing passes
        let mut lost = Net::new(&rules(10.0, 0, 1.0, f64::INFINITY), 2, &[true], 0, &Stream::new(1, 0));
        lost.exchange(pos.iter().copied(), &mut |_| {});
        lost.call_to(0, 0, &mut |_| {});
        assert!(!has_bit(lost.targets_of(1), 0));
    }

    #[test]
    fn the_station_credits_threats_it_hears_of() {
        // station at the origin hearing 5 m: vehicle 0 at 3 m, vehicle 1 at 12 m linked to it, 2 alone
        let pos = [(3.0, 0.0), (12.0, 0.0), (40.0, 0.0)];
        let mut net = Net::new(&rules(10.0, 0, 0.0, 5.0), 3, &[true, false, true], 0, &Stream::new(1, 0));
        let mut credited = Vec::new();
        net.exchange(pos.iter().copied(), &mut |t| credited.push(t));
        net.call_to(1, 0, &mut |t| credited.push(t)); // through vehicle 0: at once
        net.call_to(1, 1, &mut |t| credited.push(t)); // a false alarm: heard, never credited
        net.call_to(2, 2, &mut |t| credited.push(t)); // out of reach
        assert_eq!(credited, [0]);
        // vehicle 2 swims to the station: heard at the next exchange
        net.exchange([(3.0, 0.0), (12.0, 0.0), (1.0, 1.0)].into_iter(), &mut |t| credited.push(t));
        assert_eq!(credited, [0, 2]);
    }
}
