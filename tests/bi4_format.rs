//! JBinaryData layout (formats.md §1): the worked byte example, round trips, strict types.

use sphyrna::output::bi4::{Array, Item, Value, decode_bytes, encode_file};

/// The 276-byte file of formats.md §1.9, transcribed from its hex dump.
const WORKED_EXAMPLE_HEX: &str = concat!(
    "2346696c654a42442044656d6f20202020202020202020202020202020202020",
    "20202020202020202020202020202020202020202020202020200a0000000000",
    "37000000060000000a4954454d0a0400000044656d6f00000000000000000400",
    "0000252e374505000000252e31354500000000010000001c000000070000000a",
    "56414c55455301000000010000004e08000000020000003c000000060000000a",
    "4954454d0a09000000504152545f30303030000000000000000004000000252e",
    "374505000000252e31354501000000000000000f000000070000000a56414c55",
    "45530000000022000000060000000a41525241590400000052686f7000000000",
    "0b000000020000000800000000007a4400407a44",
);

fn worked_example_bytes() -> Vec<u8> {
    let hex: String = WORKED_EXAMPLE_HEX
        .chars()
        .filter(|c| c.is_ascii_hexdigit())
        .collect();
    (0..hex.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&hex[i..i + 2], 16).unwrap())
        .collect()
}

fn demo_item() -> Item {
    let mut root = Item::new("Demo");
    root.set("N", Value::Uint(2));
    let mut part = Item::new("PART_0000");
    part.array("Rhop", Array::Float(vec![1000.0, 1001.0]));
    root.items.push(part);
    root
}

#[test]
fn writer_matches_the_worked_byte_example() {
    let want = worked_example_bytes();
    assert_eq!(want.len(), 276, "transcription of the example");
    let got = encode_file(&demo_item());
    assert_eq!(got.len(), 276);
    for (i, (a, b)) in got.iter().zip(&want).enumerate() {
        assert_eq!(a, b, "byte 0x{i:03x} differs");
    }
}

#[test]
fn reader_reads_the_worked_example() {
    let items = decode_bytes(&worked_example_bytes(), "Demo").unwrap();
    assert_eq!(items.len(), 1);
    assert_eq!(items[0], demo_item());
}

#[test]
fn round_trip_of_every_value_and_array_type() {
    let mut root = Item::new("JPartDataBi4");
    root.set("t", Value::Text("abc".into()))
        .set("b", Value::Bool(true))
        .set("i", Value::Int(-3))
        .set("u", Value::Uint(7))
        .set("ll", Value::Llong(-9))
        .set("ul", Value::Ullong(1 << 40))
        .set("f", Value::Float(1.5))
        .set("d", Value::Double(2.25))
        .set("f3", Value::Float3([1.0, 2.0, 3.0]))
        .set("d3", Value::Double3([4.0, 5.0, 6.0]));
    let mut part = Item::new("PART_0001").hidden();
    part.array("Idp", Array::Uint(vec![3, 1, 2]))
        .array("Pos", Array::Float3(vec![[0.1, 0.2, 0.3]; 3]))
        .array("Posd", Array::Double3(vec![[0.1, 0.2, 0.3]; 3]))
        .array("Motive", Array::Uchar(vec![1, 2, 3]))
        .array("Us", Array::Ushort(vec![9, 8, 7]))
        .array("D", Array::Double(vec![1.0, 2.0, 3.0]));
    root.items.push(part);
    let bytes = encode_file(&root);
    let back = decode_bytes(&bytes, "JPartDataBi4").unwrap();
    assert_eq!(back[0], root);
    // encode_file reserves the file at once: its bound holds (no regrowth of a Part file).
    assert!(
        root.encoded_len_bound() + 64 >= bytes.len(),
        "bound {} for {} bytes",
        root.encoded_len_bound(),
        bytes.len()
    );
    assert!(demo_item().encoded_len_bound() + 64 >= encode_file(&demo_item()).len());
}

#[test]
fn typed_getters_reject_the_wrong_type() {
    let mut it = Item::new("PART_0000");
    it.set("Npok", Value::Int(5));
    let e = it.get_u32("Npok").unwrap_err();
    assert!(
        e.contains("Npok") && e.contains("int") && e.contains("uint"),
        "{e}"
    );
}

#[test]
fn reader_rejects_truncated_files_and_wrong_codes() {
    let bytes = encode_file(&demo_item());
    for cut in [10, 64, 100, 200, 275] {
        let e = decode_bytes(&bytes[..cut], "Demo").unwrap_err();
        assert!(!e.is_empty());
    }
    let e = decode_bytes(&bytes, "JPartDataBi4").unwrap_err();
    assert!(e.contains("Demo") && e.contains("JPartDataBi4"), "{e}");
    let mut bad = bytes.clone();
    bad[0] = b'X';
    assert!(decode_bytes(&bad, "Demo").is_err());
}
