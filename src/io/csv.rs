//! CSV orientations: one `x,y,z,w` quaternion a row, with an optional `x,y,z,w` header line.

/// Parses CSV text; errors are `(location, message)`.
pub fn parse(text: &str) -> Result<Vec<[f64; 4]>, (String, String)> {
    let mut out = Vec::new();
    let mut seen_first = false;
    for (index, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let location = format!("line {}", index + 1);
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let first = !seen_first;
        seen_first = true;
        if first && fields.iter().map(|f| f.to_ascii_lowercase()).eq(["x", "y", "z", "w"]) {
            continue;
        }
        if fields.len() != 4 {
            return Err((location, format!("expected 4 fields x,y,z,w, found {}", fields.len())));
        }
        let mut q = [0.0; 4];
        for (k, (value, field)) in q.iter_mut().zip(&fields).enumerate() {
            *value = field.parse().map_err(|_| {
                let hint = if first { " (a header line must read x,y,z,w)" } else { "" };
                (location.clone(), format!("field {} `{field}` is not a number{hint}", k + 1))
            })?;
        }
        out.push(q);
    }
    Ok(out)
}

/// Formats quaternions as CSV with an `x,y,z,w` header, each number in the shortest form
/// that reads back to the same f64.
pub fn format(quats: &[[f64; 4]]) -> String {
    let mut s = String::with_capacity(16 + quats.len() * 80);
    s.push_str("x,y,z,w\n");
    for q in quats {
        s.push_str(&format!("{},{},{},{}\n", q[0], q[1], q[2], q[3]));
    }
    s
}
