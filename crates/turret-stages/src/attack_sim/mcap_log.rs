//! MCAP logs of recorded engagements: JSON messages with JSON schemas on sim
//! time. The 3D scene uses the Foxglove well-known schemas
//! (`foxglove.SceneUpdate`, `foxglove.PosesInFrame`) so the file opens in
//! Foxglove's 3D panel; turret state, drone states and events use this
//! project's own schemas.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use anyhow::Context;
use mcap::records::MessageHeader;
use nalgebra::{UnitQuaternion, Vector3};
use serde_json::{Value, json};
use turret_sim::engagement::{EngagementResult, EventKind, Frame};
use turret_sim::strategy::Phase;

/// Trail length in recorded frames.
const TRAIL: usize = 40;
/// Length of the drawn barrel, m.
pub const BARREL: f64 = 12.0;

fn xyz(v: &Vector3<f64>) -> Value {
    json!({"x": v.x, "y": v.y, "z": v.z})
}

fn stamp(t: f64) -> Value {
    let ns = (t * 1e9).round() as u64;
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({"r": r, "g": g, "b": b, "a": a})
}

fn identity_pose(at: &Vector3<f64>) -> Value {
    json!({"position": xyz(at), "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}})
}

/// Body orientation: yaw about z, then tilt the z axis onto the thrust axis.
pub fn orientation(axis: &Vector3<f64>, yaw: f64) -> UnitQuaternion<f64> {
    let q_yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
    let q_tilt = UnitQuaternion::rotation_between(&Vector3::z(), axis)
        .unwrap_or_else(UnitQuaternion::identity);
    q_tilt * q_yaw
}

pub fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::Dive => "dive",
        Phase::Approach => "approach",
        Phase::Spiral => "spiral",
    }
}

fn schema_object(title: &str, properties: Value) -> Vec<u8> {
    let s = json!({"$schema": "https://json-schema.org/draft/2020-12/schema", "title": title, "type": "object", "properties": properties});
    serde_json::to_vec(&s).expect("static schema")
}

fn vec3_schema() -> Value {
    json!({"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}})
}

fn time_schema() -> Value {
    json!({"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}})
}

fn pose_schema() -> Value {
    json!({"type": "object", "properties": {"position": vec3_schema(), "orientation": {"type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}}}})
}

struct Channels {
    turret: u16,
    drones: u16,
    events: u16,
    poses: u16,
    scene: u16,
}

fn add_channels<W: std::io::Write + std::io::Seek>(
    w: &mut mcap::Writer<W>,
) -> anyhow::Result<Channels> {
    let meta = BTreeMap::new();
    let color_schema = json!({"type": "object", "properties": {"r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"}, "a": {"type": "number"}}});
    let turret = w.add_schema(
        "turret_repro.TurretState",
        "jsonschema",
        &schema_object(
            "turret_repro.TurretState",
            json!({
        "timestamp": time_schema(), "pan_rad": {"type": "number"}, "tilt_rad": {"type": "number"},
        "aim": vec3_schema(), "target": {"type": ["integer", "null"]}}),
        ),
    )?;
    let drones = w.add_schema("turret_repro.DroneStates", "jsonschema", &schema_object("turret_repro.DroneStates", json!({
        "timestamp": time_schema(), "drones": {"type": "array", "items": {"type": "object", "properties": {
            "id": {"type": "integer"}, "alive": {"type": "boolean"}, "phase": {"type": "string"},
            "position": vec3_schema(), "velocity": vec3_schema(), "speed": {"type": "number"},
            "yaw_rad": {"type": "number"}, "tilt_rad": {"type": "number"}, "thrust_n": {"type": "number"}}}}})))?;
    let events = w.add_schema("turret_repro.EngagementEvent", "jsonschema", &schema_object("turret_repro.EngagementEvent", json!({
        "timestamp": time_schema(), "kind": {"type": "string", "enum": ["kill", "hit"]}, "drone": {"type": "integer"},
        "position": vec3_schema()})))?;
    let poses = w.add_schema("foxglove.PosesInFrame", "jsonschema", &schema_object("foxglove.PosesInFrame", json!({
        "timestamp": time_schema(), "frame_id": {"type": "string"}, "poses": {"type": "array", "items": pose_schema()}})))?;
    let primitive = json!({"type": "object"});
    let scene = w.add_schema("foxglove.SceneUpdate", "jsonschema", &schema_object("foxglove.SceneUpdate", json!({
        "deletions": {"type": "array", "items": {"type": "object"}},
        "entities": {"type": "array", "items": {"type": "object", "properties": {
            "timestamp": time_schema(), "frame_id": {"type": "string"}, "id": {"type": "string"},
            "lifetime": time_schema(), "frame_locked": {"type": "boolean"},
            "metadata": {"type": "array", "items": primitive}, "arrows": {"type": "array", "items": primitive},
            "cubes": {"type": "array", "items": primitive}, "spheres": {"type": "array", "items": primitive},
            "cylinders": {"type": "array", "items": primitive}, "lines": {"type": "array", "items": primitive},
            "triangles": {"type": "array", "items": primitive}, "texts": {"type": "array", "items": primitive},
            "models": {"type": "array", "items": primitive}, "color": color_schema}}}})))?;
    Ok(Channels {
        turret: w.add_channel(turret, "/turret", "json", &meta)?,
        drones: w.add_channel(drones, "/drones", "json", &meta)?,
        events: w.add_channel(events, "/events", "json", &meta)?,
        poses: w.add_channel(poses, "/drones/poses", "json", &meta)?,
        scene: w.add_channel(scene, "/scene", "json", &meta)?,
    })
}

fn entity(t: f64, id: &str) -> serde_json::Map<String, Value> {
    let v = json!({"timestamp": stamp(t), "frame_id": "world", "id": id, "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": false, "metadata": [], "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
        "lines": [], "triangles": [], "texts": [], "models": []});
    match v {
        Value::Object(m) => m,
        _ => unreachable!(),
    }
}

fn scene_update(
    frames: &[Frame],
    k: usize,
    kills: &[Vector3<f64>],
    safety_radius: f64,
    top: f64,
) -> Value {
    let f = &frames[k];
    let mut drones = entity(f.time, "drones");
    let mut spheres = Vec::new();
    let mut lines = Vec::new();
    for (i, d) in f.drones.iter().enumerate().filter(|(i, _)| f.alive[*i]) {
        let c = match f.phases[i] {
            Phase::Spiral => color(0.1, 0.6, 0.1, 1.0),
            Phase::Approach => color(0.1, 0.3, 0.9, 1.0),
            Phase::Dive => color(0.9, 0.5, 0.0, 1.0),
        };
        spheres.push(json!({"pose": identity_pose(&d.position), "size": {"x": 0.8, "y": 0.8, "z": 0.8}, "color": c}));
        let from = k.saturating_sub(TRAIL);
        let pts: Vec<Value> = frames[from..=k]
            .iter()
            .map(|g| xyz(&g.drones[i].position))
            .collect();
        lines.push(json!({"type": 0, "pose": identity_pose(&Vector3::zeros()), "thickness": 2.0, "scale_invariant": true,
            "points": pts, "color": color(0.4, 0.4, 0.4, 0.8), "colors": [], "indices": []}));
    }
    drones.insert("spheres".into(), Value::Array(spheres));
    drones.insert("lines".into(), Value::Array(lines));
    let mut barrel = entity(f.time, "barrel");
    let aim = f.turret.aim();
    barrel.insert(
        "lines".into(),
        json!([{"type": 0, "pose": identity_pose(&Vector3::zeros()), "thickness": 5.0,
        "scale_invariant": true, "points": [xyz(&Vector3::zeros()), xyz(&(aim * BARREL))],
        "color": color(0.8, 0.0, 0.0, 1.0), "colors": [], "indices": []}]),
    );
    let mut cylinder = entity(f.time, "safety_cylinder");
    cylinder.insert("cylinders".into(), json!([{"pose": identity_pose(&Vector3::new(0.0, 0.0, top / 2.0)),
        "size": {"x": 2.0 * safety_radius, "y": 2.0 * safety_radius, "z": top}, "bottom_scale": 1.0, "top_scale": 1.0,
        "color": color(0.2, 0.8, 0.2, 0.15)}]));
    let mut dead = entity(f.time, "kills");
    dead.insert(
        "spheres".into(),
        Value::Array(
            kills
                .iter()
                .map(|p| {
                    json!({"pose": identity_pose(p),
        "size": {"x": 0.6, "y": 0.6, "z": 0.6}, "color": color(0.9, 0.0, 0.0, 0.9)})
                })
                .collect(),
        ),
    );
    json!({"deletions": [], "entities": [drones, barrel, cylinder, dead]})
}

/// Writes `result` (recorded with frames) to `path`.
pub fn write(path: &Path, result: &EngagementResult, safety_radius: f64) -> anyhow::Result<()> {
    let file = File::create(path).with_context(|| format!("creating {}", path.display()))?;
    let opts = mcap::WriteOptions::new().compression(None).profile("");
    let mut w = mcap::Writer::with_options(BufWriter::new(file), opts)?;
    let ch = add_channels(&mut w)?;
    let top = result.frames.first().map_or(10.0, |f| {
        f.drones.iter().map(|d| d.position.z).fold(10.0, f64::max)
    });
    let mut seq = 0u32;
    let mut put = |w: &mut mcap::Writer<BufWriter<File>>,
                   channel: u16,
                   t: f64,
                   msg: &Value|
     -> anyhow::Result<()> {
        seq += 1;
        let ns = (t * 1e9).round() as u64;
        let header = MessageHeader {
            channel_id: channel,
            sequence: seq,
            log_time: ns,
            publish_time: ns,
        };
        w.write_to_known_channel(&header, &serde_json::to_vec(msg)?)?;
        Ok(())
    };
    let mut events = result.events.iter().peekable();
    let mut kills: Vec<Vector3<f64>> = Vec::new();
    for (k, f) in result.frames.iter().enumerate() {
        while let Some(e) = events.next_if(|e| e.time <= f.time + 1e-9) {
            let kind = if e.kind == EventKind::Kill {
                "kill"
            } else {
                "hit"
            };
            if e.kind == EventKind::Kill {
                kills.push(e.position);
            }
            put(
                &mut w,
                ch.events,
                e.time,
                &json!({"timestamp": stamp(e.time), "kind": kind, "drone": e.drone, "position": xyz(&e.position)}),
            )?;
        }
        let aim = f.turret.aim();
        put(
            &mut w,
            ch.turret,
            f.time,
            &json!({"timestamp": stamp(f.time), "pan_rad": f.turret.pan, "tilt_rad": f.turret.tilt, "aim": xyz(&aim), "target": f.target}),
        )?;
        let drones: Vec<Value> = f.drones.iter().enumerate().map(|(i, d)| json!({
            "id": i, "alive": f.alive[i], "phase": phase_name(f.phases[i]), "position": xyz(&d.position),
            "velocity": xyz(&d.velocity), "speed": d.velocity.norm(), "yaw_rad": d.yaw(), "tilt_rad": d.tilt(), "thrust_n": d.thrust})).collect();
        put(
            &mut w,
            ch.drones,
            f.time,
            &json!({"timestamp": stamp(f.time), "drones": drones}),
        )?;
        let poses: Vec<Value> = f.drones.iter().enumerate().filter(|(i, _)| f.alive[*i]).map(|(_, d)| {
            let q = orientation(&d.thrust_axis, d.yaw());
            json!({"position": xyz(&d.position), "orientation": {"x": q.i, "y": q.j, "z": q.k, "w": q.w}})
        }).collect();
        put(
            &mut w,
            ch.poses,
            f.time,
            &json!({"timestamp": stamp(f.time), "frame_id": "world", "poses": poses}),
        )?;
        put(
            &mut w,
            ch.scene,
            f.time,
            &scene_update(&result.frames, k, &kills, safety_radius, top),
        )?;
    }
    w.finish()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;
    use turret_sim::{Engagement, Formation, Setup, SimConfig, Strategy};

    #[test]
    fn mcap_round_trips_with_schemas_and_sim_time() {
        let mut cfg = SimConfig::default();
        cfg.formation.n = 4;
        cfg.formation.rows = 2;
        let setup = Setup {
            formation: Formation::Cylinder,
            strategy: Strategy::Indirect,
            xi: 0.5,
            distance: 15.0,
        };
        let result = Engagement::new(&cfg, setup).run(Some(20));
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("e.mcap");
        write(&path, &result, cfg.safety_radius()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let mut per_topic: BTreeMap<String, (String, usize)> = BTreeMap::new();
        let mut last_time = BTreeMap::new();
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            let m = m.unwrap();
            let schema = m
                .channel
                .schema
                .as_ref()
                .map(|s| s.name.clone())
                .unwrap_or_default();
            assert_eq!(m.channel.message_encoding, "json");
            let v: Value = serde_json::from_slice(&m.data).unwrap();
            assert!(v.is_object());
            let prev = last_time
                .insert(m.channel.topic.clone(), m.log_time)
                .unwrap_or(0);
            assert!(
                m.log_time >= prev,
                "sim time runs forward on {}",
                m.channel.topic
            );
            per_topic
                .entry(m.channel.topic.clone())
                .or_insert((schema, 0))
                .1 += 1;
        }
        assert_eq!(per_topic["/scene"].0, "foxglove.SceneUpdate");
        assert_eq!(per_topic["/drones/poses"].0, "foxglove.PosesInFrame");
        assert_eq!(per_topic["/turret"].1, result.frames.len());
        assert_eq!(per_topic["/events"].1, result.events.len());
        assert_eq!(
            *last_time.get("/turret").unwrap(),
            (result.time * 1e9).round() as u64
        );
    }

    #[test]
    fn orientation_puts_body_z_on_the_thrust_axis() {
        let axis = Vector3::new(0.3, -0.2, 0.9).normalize();
        let q = orientation(&axis, 1.0);
        assert!((q * Vector3::z() - axis).norm() < 1e-12);
    }
}
