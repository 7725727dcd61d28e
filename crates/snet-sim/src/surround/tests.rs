//! Tests of the surround's geometry and roles.

use super::*;

#[test]
fn the_holder_is_closest_to_the_others() {
    let r = RobotId;
    let table = BTreeMap::from([
        ((r(0), r(1)), 1.0),
        ((r(0), r(2)), 1.0),
        ((r(1), r(2)), 1.9),
    ]);
    assert_eq!(closest_to_others(&table), Some(r(0)));
}
