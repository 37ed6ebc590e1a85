//! The paper's NN law stepped on a fixed set of samples, for counting what one control step
//! costs: under `valgrind --tool=callgrind`, the instructions of a step are the run's total
//! over its steps (repeatable where timings on a shared host are not). `nn-sea` and
//! `nn-rigid` step `ImpedanceController::step` (the paper scenario's consistent NN law on
//! the SEA plant or the rigid arm); `network` steps the network alone, as the law steps it
//! (`benches::paper_step::NetworkStep`: the basis and the fused `RbfNet::predict_adapt` of the
//! stacked `M̂, Ĉ, Ĝ` rows with the signals of update (17)). The samples are those of the
//! `controller_step` benchmarks.
//!
//! `cargo run --release -p benches --example nn_steps -- nn-sea 20000`

use std::hint::black_box;

use benches::paper_step::{DT, NetworkStep, network_samples, samples, table};
use impedance_ctrl::{ControllerSpec, ImpedanceController, PlantKind};
use nalgebra::Vector2;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let what = args.next().unwrap_or_else(|| "nn-sea".into());
    let steps: usize = args.next().map_or(Ok(20_000), |s| s.parse())?;
    let nn = ControllerSpec::default().network::<2, 9>()?;
    let (kind, sea) = match what.as_str() {
        "nn-sea" | "network" => (PlantKind::TaskSea, true),
        "nn-rigid" => (PlantKind::Rigid, false),
        other => return Err(format!("unknown run {other:?}: nn-sea, nn-rigid or network").into()),
    };
    if what == "network" {
        let inputs = network_samples(&nn)?;
        let mut network = NetworkStep::new(&nn);
        for k in 0..steps {
            black_box(network.step(black_box(&inputs[k % inputs.len()]), DT)?);
        }
        println!(
            "network: {steps} steps, ‖W‖ = {:.6e}",
            network.weights().norm()
        );
        return Ok(());
    }
    let samples = samples(kind)?;
    let mut controller = ImpedanceController::new(table(sea).validate::<2>()?, nn);
    let mut last = Vector2::zeros();
    for k in 0..steps {
        let (m, r) = &samples[k % samples.len()];
        last = controller.step(black_box(m), black_box(r), DT)?;
    }
    println!("{what}: {steps} steps, last command {last:?}");
    Ok(())
}
