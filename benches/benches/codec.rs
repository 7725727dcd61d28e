//! Criterion benches of the §2.2 message codec.

use criterion::{Criterion, criterion_group, criterion_main};
use snet_core::ids::{RobotId, SElementId};
use snet_core::protocol::{
    Coord, GradientComponent, Message, RobotCommand, SElementCommand, decode, encode_into,
};
use std::hint::black_box;

fn codec(c: &mut Criterion) {
    let msgs = [
        Message::SElement {
            new: true,
            sender: SElementId(9),
            command: SElementCommand::Gradient {
                robot: RobotId(3),
                gx: GradientComponent(25),
                gy: GradientComponent(-50),
            },
        },
        Message::Robot {
            new: false,
            sender: RobotId(5),
            command: RobotCommand::TalkToOrigin {
                first: (SElementId(10), Coord(1000), Coord(500)),
                second: (SElementId(11), Coord(-1000), Coord(0)),
            },
        },
    ];
    for (name, m) in ["gradient", "talk_to_origin"].into_iter().zip(&msgs) {
        let mut buf = Vec::with_capacity(32);
        c.bench_function(&format!("encode/{name}"), |b| {
            b.iter(|| {
                buf.clear();
                encode_into(black_box(m), &mut buf).ok();
            })
        });
        buf.clear();
        encode_into(m, &mut buf).ok();
        c.bench_function(&format!("decode/{name}"), |b| {
            b.iter(|| decode(black_box(&buf)))
        });
    }
}

criterion_group!(benches, codec);
criterion_main!(benches);
