//! The integration-test binary of the snet workspace. One module per concern:

mod behaviours; // home sensors, clique-frame goals, parameters, odometry noise
mod common; // helpers the tests share (loading a shipped scenario)
mod determinism; // golden size + FNV-1a digest of a noisy run, reruns byte-identical
mod faults; // loss and bit errors on every channel: named outcomes, reception accounting
mod in_loop; // s-clique formation over the radio inside the simulation loop
mod limit; // the physical limit: a robot that knows the source takes it; every shipped run has one
mod link; // robot ↔ s-element messages: the §3.1.3 fix and the X1000100 gradient
mod paths; // §3.3: the distributed Eikonal over the radio, paths around a wall and along a road
mod rd_stripes; // §5.3 stripes grown by reaction–diffusion over the radio: the 9-of-12 bar, loss, messages
mod robustness; // random mutations of the shipped scenarios: a named error or a run, never a panic
mod scenarios; // every shipped scenario file parses, validates and round-trips
mod shared_medium; // the S-Net on the shared radio medium: §5.1 at 250 kbit/s, receptions add up
mod shuttle; // §5.3: back and forth between Home and a source that visits lower
mod surround; // §5.2: surround a source with and without the S-Net (robot-to-robot channel)
mod thesis_5_1; // §5.1 on-board gradient ascent, without and with sensor noise
mod threads; // same bytes at 1, 2 and 3 threads: in-loop formation, the distributed Eikonal
mod tidy; // repository rules: module docs, ARCHITECTURE.md paths, snet-core purity
mod tidy_structure; // import graphs without cycles, layers, one node-program driver, no global state, named items exist
