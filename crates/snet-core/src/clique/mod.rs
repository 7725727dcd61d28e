//! S-cliques (placeholder while written).
