//! The integration-test binary of the snet workspace. One module per concern:

mod scenarios; // every shipped scenario file parses, validates and round-trips
mod tidy; // repository rules: module docs, ARCHITECTURE.md paths, snet-core purity
