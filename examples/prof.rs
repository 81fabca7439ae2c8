use retrorig::descent::*;
use retrorig::sampling::*;
use std::time::Instant;
fn main() {
    let s = Scenario::embedded();
    let cond = Conditions::new(288.0, &TemperatureModel::default(), SlopeForm::Corrected);
    let n = 5_000_000u64;
    let mut rng = chunk_rng(1, 0);
    let mut smp = Sample([0.0; N_VARS]);
    let t0 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        s.draw(&mut rng, &mut smp);
        acc += smp.0[3];
    }
    let d1 = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    for _ in 0..n {
        s.draw(&mut rng, &mut smp);
        let c = s.case(&smp);
        let l = land(&c, &cond);
        acc += l.vi;
    }
    let d2 = t0.elapsed().as_secs_f64();
    s.draw(&mut rng, &mut smp);
    let c = s.case(&smp);
    let t0 = Instant::now();
    let mut c2 = c;
    for i in 0..n {
        c2.mass_kg = c.mass_kg + (i % 100) as f64;
        let l = land(&c2, &cond);
        acc += l.vi;
    }
    let d3 = t0.elapsed().as_secs_f64();
    println!(
        "draw {:.1} ns, draw+land {:.1} ns, land only {:.1} ns  ({acc})",
        d1 / n as f64 * 1e9,
        d2 / n as f64 * 1e9,
        d3 / n as f64 * 1e9
    );
}
