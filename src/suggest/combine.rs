//! Changes made together, where no single change certifies the failing rows: the
//! nearest single change, then the nearest pair, and so on, each extended by the
//! closest change of each kind not in it ([`extended`]), up to [`MAX_CHANGES`].

use super::change::Change;
use super::trial::Trial;

/// The most changes made together in one trial.
pub const MAX_CHANGES: usize = 4;

/// The combination of `n` changes among `trials` that left the fewest kg not passing
/// (the earlier on a tie), with the closest change of each kind not in it
/// ([`closest_of_each_kind`]), closest first: where no combination of `n` certifies,
/// one more change on the one that came nearest. A kind that freed nothing alone is
/// not added: on the embedded data every such pair left what its other change left.
pub(super) fn extended(trials: &[Trial], base_kg: f64, n: usize) -> Vec<Vec<Change>> {
    let Some(pair) = trials
        .iter()
        .filter(|t| t.refused.is_none() && t.changes.len() == n)
        .min_by(|a, b| a.kg_not_passing.total_cmp(&b.kg_not_passing))
    else {
        return Vec::new();
    };
    let mut third = closest_of_each_kind(trials, base_kg);
    third.retain(|t| pair.changes.iter().all(|c| c.kind != t.changes[0].kind));
    // Stable: equal kg keep the data's order.
    third.sort_by(|a, b| a.kg_not_passing.total_cmp(&b.kg_not_passing));
    third
        .into_iter()
        .map(|t| {
            let mut v = pair.changes.clone();
            v.push(t.changes[0]);
            v
        })
        .collect()
}

/// For the trials of single changes: the closest trial of each kind (fewest kg left
/// not passing; the earlier tried on a tie) among the kinds that freed some load alone
/// (`base_kg` is what the data as they are leave), in the data's order.
pub(super) fn closest_of_each_kind(trials: &[Trial], base_kg: f64) -> Vec<&Trial> {
    let mut best: Vec<&Trial> = Vec::new();
    for (t, kind) in trials
        .iter()
        .filter(|t| t.refused.is_none())
        .filter_map(|t| Some((t, t.single()?.kind)))
    {
        match best.iter_mut().find(|b| b.alone_of(kind)) {
            Some(b) if t.kg_not_passing < b.kg_not_passing => *b = t,
            Some(_) => {}
            None => best.push(t),
        }
    }
    best.retain(|t| t.kg_not_passing < base_kg - 1e-9);
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::design_space::ChangeKind;
    use crate::suggest::change::words;

    fn trial(kind: ChangeKind, value: f64, kg: f64, refused: bool) -> Trial {
        let changes = vec![Change { kind, value }];
        Trial {
            words: words(&changes),
            changes,
            refused: refused.then(|| "no".to_string()),
            seed: 0,
            rows: 2,
            passed: 1,
            kg_not_passing: kg,
            freed: vec![true, false],
            cases: 0,
        }
    }

    #[test]
    fn pairs_and_triples_extend_the_nearest_by_the_closest_change_of_each_other_kind() {
        use ChangeKind::*;
        let trials = [
            trial(AddPrimaryMotor, 5.0, 40.0, false),
            trial(AddPrimaryMotor, 10.0, 0.0, true),
            trial(AddPrimaryMotor, 15.0, 30.0, false),
            trial(PrimaryBurnTime, 0.95, 50.0, false),
            trial(PrimaryBurnTime, 1.05, 50.0, false),
            trial(SustainerBurnTime, 1.1, 10.0, false),
            // Frees nothing alone (60 kg not passing as the data are): never added.
            trial(ThrustTolerance, 0.5, 60.0, false),
        ];
        let pairs = extended(&trials, 60.0, 1);
        let values: Vec<Vec<f64>> = pairs
            .iter()
            .map(|p| p.iter().map(|c| c.value).collect())
            .collect();
        // The nearest single change, 1.1 (10 kg), takes the closest of each other
        // kind, closest first: 15 kN (30 kg; the refused 10 kN never), then 0.95 (the
        // earlier of two at 50 kg). One pair per other kind, not every pair of kinds.
        assert_eq!(values, [vec![1.1, 15.0], vec![1.1, 0.95]]);
        assert_eq!(
            words(&pairs[0]),
            "sustainer burn time × 1.1 and add a 15 kN primary motor"
        );
        // No pair tried yet: no triple.
        assert!(extended(&trials, 60.0, 2).is_empty());
        // The pair that came nearest (1.1 with 0.95: 5 kg) takes the closest of each
        // other kind that freed something: 15 kN.
        let mut with_pairs = trials.to_vec();
        for (p, kg) in pairs.iter().zip([8.0, 5.0]) {
            with_pairs.push(Trial {
                changes: p.clone(),
                words: words(p),
                kg_not_passing: kg,
                ..trial(AddPrimaryMotor, 0.0, kg, false)
            });
        }
        let triples = extended(&with_pairs, 60.0, 2);
        let values: Vec<Vec<f64>> = triples
            .iter()
            .map(|p| p.iter().map(|c| c.value).collect())
            .collect();
        assert_eq!(values, [vec![1.1, 0.95, 15.0]]);
        assert_eq!(
            words(&triples[0]),
            "sustainer burn time × 1.1, primary burn time × 0.95 and add a 15 kN primary motor"
        );
    }
}
