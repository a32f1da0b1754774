//! The one conversion each way between the link's messages and proto's loses nothing.

use link::{StateSample, VelocityCommand};

#[test]
fn state_sample_survives_link_to_proto_and_back() {
    let link = StateSample {
        t_s: 12.5,
        position: [-260.25, 80.5, 61.75],
        velocity: [4.125, -0.375, 0.0625],
        seq: 0x0123_4567_89ab_cdef,
    };
    let wire = link.to_wire();
    assert_eq!(
        wire,
        proto::plant_to_uav::StateSample {
            t_s: 12.5,
            position: [-260.25, 80.5, 61.75],
            velocity: [4.125, -0.375, 0.0625],
        }
    );
    assert_eq!(StateSample::from_wire(link.seq, &wire), link);
}

#[test]
fn state_sample_survives_proto_to_link_and_back() {
    let wire = proto::plant_to_uav::StateSample {
        t_s: 0.1,
        position: [1.5, -2.25, 3.0],
        velocity: [-4.5, 5.75, -6.0],
    };
    let link = StateSample::from_wire(7, &wire);
    assert_eq!(link.seq, 7);
    assert_eq!(link.to_wire(), wire);
}

#[test]
fn velocity_command_survives_link_to_proto_and_back() {
    let link = VelocityCommand {
        t_s: 33.25,
        velocity: [-1.5, 2.75, -0.125],
        seq: u64::MAX - 3,
    };
    let wire = link.to_wire();
    assert_eq!(
        wire,
        proto::uav_to_plant::VelocityCommand {
            t_s: 33.25,
            velocity: [-1.5, 2.75, -0.125],
        }
    );
    assert_eq!(VelocityCommand::from_wire(link.seq, &wire), link);
}

#[test]
fn velocity_command_survives_proto_to_link_and_back() {
    let wire = proto::uav_to_plant::VelocityCommand {
        t_s: 1.75,
        velocity: [3.5, -4.25, 0.5],
    };
    let link = VelocityCommand::from_wire(42, &wire);
    assert_eq!(link.seq, 42);
    assert_eq!(link.to_wire(), wire);
}
