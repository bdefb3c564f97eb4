//! Sanity test of the vector-file reader itself (counts from the files' own text).
mod common;

#[test]
fn reads_every_vector_file() {
    // kiss-blheli32.hex.txt has 6 frames of 10 bytes (its header says so).
    let kiss = common::load_vectors("kiss-blheli32.hex.txt");
    assert_eq!(kiss.len(), 6);
    assert!(
        kiss.iter()
            .all(|v| v.bytes.len() == 10 && v.time_s.is_none())
    );
    // hobbywing-platinum-v4.hex.txt: 8 frames with timestamps, first at 0.065625 s.
    let v4 = common::load_vectors("hobbywing-platinum-v4.hex.txt");
    assert_eq!(v4.len(), 8);
    assert_eq!(v4[0].time_s, Some(0.065625));
    assert_eq!(v4[0].bytes.len(), 13);
}
