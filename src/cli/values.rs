//! The command line's own value parsers: counts as people write them (1e6), seeds, views and
//! layers, each refusing a bad value with what to give instead.

pub fn parse_view(name: &str) -> Result<swingtwist::plot::View, String> {
    use swingtwist::plot::View;
    View::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = View::ALL.iter().map(|v| v.name()).collect();
        format!("unknown view `{name}`; the views are {}", names.join(", "))
    })
}

pub fn parse_layer(name: &str) -> Result<swingtwist::plot::Layer, String> {
    use swingtwist::plot::Layer;
    Layer::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Layer::ALL.iter().map(|l| l.name()).collect();
        format!("unknown layer `{name}`; the layers are {}", names.join(", "))
    })
}

/// A count as people write it: 1000000, 1_000_000, 1e6 or 2.5e6 (a whole number), at most
/// what `T` holds.
pub fn parse_count<T: TryFrom<u64> + CountLimit>(text: &str) -> Result<T, String> {
    let plain = text.replace('_', "");
    let too_large = || format!("`{text}` is too large: the most this takes is {}", T::MAX);
    let value = match plain.parse::<u64>() {
        Ok(v) => v,
        Err(_) if !plain.is_empty() && plain.bytes().all(|b| b.is_ascii_digit()) => return Err(too_large()),
        Err(_) => match plain.parse::<f64>() {
            Ok(x) if x >= 0.0 && x.fract() == 0.0 && x < u64::MAX as f64 => x as u64,
            Ok(x) if x.fract() == 0.0 && x >= u64::MAX as f64 => return Err(too_large()),
            _ => return Err(format!("`{text}` is not a count: give a whole number such as 1000000 or 1e6")),
        },
    };
    T::try_from(value).map_err(|_| too_large())
}

/// The largest count of a count's type, for [`parse_count`]'s message.
pub trait CountLimit {
    const MAX: u64;
}

impl CountLimit for u32 {
    const MAX: u64 = u32::MAX as u64;
}

impl CountLimit for u64 {
    const MAX: u64 = u64::MAX;
}

impl CountLimit for usize {
    const MAX: u64 = usize::MAX as u64;
}

/// A seed: a whole number from 0 to 2⁶⁴ − 1 (`-1` is refused as a seed, not taken for a flag).
pub fn parse_seed(text: &str) -> Result<u64, String> {
    text.parse::<u64>().map_err(|_| format!("`{text}` is not a seed: give a whole number from 0 to {}", u64::MAX))
}
