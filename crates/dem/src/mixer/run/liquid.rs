//! A wet run's liquid series: the rows of `liquid.csv` (the ranks' sums on ranks, with the
//! liquid's conservation checked at every row) and each particle's liquid for the frames.

use super::MixRun;
use crate::engine::liquid::LiquidSums;
use crate::mixer::scene::ADDITIVE;

/// The CSV header of a wet run's liquid series (`liquid.csv`): the shares of the total liquid
/// on each species' films and in bridges (paper Fig. 11a), the bridges (particle–particle and
/// particle–wall), the total, and the mean and largest particle–particle bridge force. Its
/// rows are the samples' and, second, the state after the first step, where the bridges of
/// the settled bed form. Two measures of each species' liquid: `liquid_share_filler` and
/// `liquid_share_additive` count its films alone (the bridges apart, in
/// `liquid_share_bridges`); the `_with_bridges` columns add each bridge's liquid split by its
/// own transfer ratio (all of a wall bridge to its particle), so that they sum to 1
/// ([`crate::engine::liquid::Liquid::sums`]). `liquid_balance_rel` is the liquid's
/// conservation: the total over the liquid the particles were loaded with, less 1 (summed
/// over the ranks on ranks); a run stops where it exceeds [`LIQUID_BALANCE`].
pub const LIQUID_HEADER: &str =
    "t_s,liquid_share_filler,liquid_share_additive,liquid_share_bridges,bridges,wall_bridges,\
     total_liquid_m3,mean_bridge_force_N,max_bridge_force_N,liquid_share_filler_with_bridges,\
     liquid_share_additive_with_bridges,liquid_balance_rel";

/// The columns of [`LIQUID_HEADER`].
pub const LIQUID_COLUMNS: usize = 12;

/// The largest relative difference between the liquid and what the particles were loaded
/// with that a run accepts. Liquid only moves between films and bridges (a subtraction and
/// an addition of the same number, or a bridge's V·TF_i and V − V·TF_i), so it is conserved
/// to the round-off of its sums: about the number of terms times 1.1e-16, under 1e-11 for a
/// million particles and bridges.
pub const LIQUID_BALANCE: f64 = 1e-9;

impl MixRun {
    /// The liquid's state now, a row of `liquid.csv` in the order of [`LIQUID_HEADER`]
    /// (wet runs; on ranks every rank calls it, and rank 0 has the row of the ranks' sums).
    ///
    /// # Errors
    /// The ranks' exchange, or liquid not conserved (more than [`LIQUID_BALANCE`] away from
    /// what the particles were loaded with).
    pub fn liquid_now(&self) -> crate::Result<Option<[f64; LIQUID_COLUMNS]>> {
        let (Some(l), Some(spec)) = (self.sim.liquid.as_ref(), self.scene.liquid.as_ref()) else {
            return Ok(None);
        };
        let p = self.sim.system.particles();
        let mut s = l.sums(p);
        let own = (0..p.len()).filter(|&k| self.ranks.is_none() || k < self.sim.system.owned());
        let mut loaded = own.fold(0.0, |a, k| a + spec.loaded_film(p.kind[k], p.mass[k]));
        if let Some(h) = &self.ranks {
            let mut mine = s.numbers();
            mine.push(loaded);
            let Some(got) = h.gather_numbers(mine)? else {
                return Ok(None);
            };
            let bad = || crate::Error::from("a rank's liquid sums are not such numbers");
            let read = |x: &Vec<f64>| LiquidSums::from_numbers(&x[..x.len().max(1) - 1]);
            s = read(&got[0]).ok_or_else(bad)?;
            loaded = got[0].last().copied().unwrap_or(0.0);
            for x in &got[1..] {
                s.add(&read(x).ok_or_else(bad)?);
                loaded += x.last().copied().unwrap_or(0.0);
            }
        }
        let total = s.total();
        let balance = if loaded > 0.0 {
            total / loaded - 1.0
        } else {
            0.0
        };
        if balance.abs() > LIQUID_BALANCE {
            return Err(format!(
                "t = {:.6} s: the liquid is {total:.12e} m³ where the particles were loaded with \
                 {loaded:.12e} m³ ({balance:.2e} relative, more than the {LIQUID_BALANCE:e} of \
                 round-off): liquid was lost or made",
                self.sim.system.time()
            )
            .into());
        }
        let share = |v: f64| if total > 0.0 { v / total } else { 0.0 };
        Ok(Some([
            self.sim.system.time(),
            share(s.film[0]),
            share(s.film[ADDITIVE as usize]),
            share(s.in_bridges),
            s.bridges,
            s.wall_bridges,
            total,
            s.mean_force(),
            s.force_max,
            share(s.with_bridges[0]),
            share(s.with_bridges[ADDITIVE as usize]),
            balance,
        ]))
    }

    /// Each particle's liquid (wet runs), by index of [`MixRun::output_particles`]: its film
    /// and half of each of its bridges [m³], and the same in weight per cent of its mass
    /// (Fig. 11b). On ranks every rank calls it, and rank 0 has the whole system's, in id
    /// order.
    ///
    /// # Errors
    /// The ranks' exchange.
    pub fn liquid_per_particle(&self) -> crate::Result<Option<(Vec<f64>, Vec<f64>)>> {
        let (Some(l), Some(spec)) = (self.sim.liquid.as_ref(), self.scene.liquid.as_ref()) else {
            return Ok(None);
        };
        let p = self.sim.system.particles();
        let mut held = l.held(p);
        let mut mass = p.mass.clone();
        if let Some(h) = &self.ranks {
            let gid = &l.ranked().expect("a rank's liquid").gid;
            let own = 0..self.sim.system.owned();
            let mine = own
                .flat_map(|k| [f64::from(gid[p.id[k] as usize]), held[k], p.mass[k]])
                .collect();
            let Some(got) = h.gather_numbers(mine)? else {
                return Ok(None);
            };
            let mut all: Vec<[f64; 3]> = (got.iter().flatten().copied().collect::<Vec<_>>())
                .chunks_exact(3)
                .map(|x| [x[0], x[1], x[2]])
                .collect();
            all.sort_by(|a, b| a[0].total_cmp(&b[0]));
            held = all.iter().map(|x| x[1]).collect();
            mass = all.iter().map(|x| x[2]).collect();
        }
        let wt = (0..held.len())
            .map(|k| 100.0 * held[k] * spec.density_kg_m3 / mass[k])
            .collect();
        Ok(Some((held, wt)))
    }
}
