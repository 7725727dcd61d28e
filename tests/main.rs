//! The integration-test binary of the snet workspace. One module per concern:

mod tidy; // repository rules: module docs, ARCHITECTURE.md paths, snet-core purity
