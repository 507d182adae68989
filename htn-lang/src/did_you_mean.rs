//! The one did-you-mean of the language, its checks and its readers: the known name
//! closest to a misspelt one.

/// Longer names get no suggestion: no one misspells a 64-byte name that they typed,
/// and the edit distance costs the product of the two lengths.
const MAX_LEN: usize = 64;

/// The candidate closest to `name` by edit distance, if it is close enough to be a
/// plausible typo: at most a third of the name's length, at least 1, and less than the
/// whole name (no guess for a one-letter name). Of equally close candidates, the first
/// in alphabetical order.
///
/// ```
/// use htn_lang::did_you_mean::closest;
/// assert_eq!(closest("poss", ["pos", "heading", "speed"]), Some("pos"));
/// assert_eq!(closest(":object", [":objects", ":init"]), Some(":objects"));
/// assert_eq!(closest("xyz", ["pos", "heading"]), None);
/// ```
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let len = name.chars().count();
    if len > MAX_LEN {
        return None;
    }
    let limit = (len / 3).max(1);
    candidates
        .into_iter()
        // The distance is at least the difference in length.
        .filter(|c| c.len().abs_diff(name.len()) <= limit * 4 && c.chars().count().abs_diff(len) <= limit)
        .map(|c| (strsim::levenshtein(name, c), c))
        .filter(|&(d, _)| d <= limit && d < len)
        .min()
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_only() {
        assert_eq!(closest("atitude", ["pre", "attitude"]), Some("attitude"));
        assert_eq!(closest("zz", ["r", "z"]), Some("z"));
        assert_eq!(closest("x", ["r", "z"]), None, "no guess for one-letter names");
        assert_eq!(closest("zzz", ["rover", "waypoint"]), None);
        assert_eq!(closest(&"a".repeat(65), ["a".repeat(64).as_str()]), None);
    }
}
