//! The one did-you-mean of the language, its checks and its readers: the known name
//! closest to a misspelt one.

/// Longer names get no suggestion: no one misspells a 64-byte name that they typed,
/// and the edit distance costs the product of the two lengths.
const MAX_LEN: usize = 64;

/// How [`closest_by`] measures a typo.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Typos {
    /// Names a user types in a domain or a PDDL file: insertions, deletions and
    /// substitutions, and no guess for a one-letter name (`p` is as likely meant as
    /// itself as it is `q`).
    #[default]
    Names,
    /// Keys of a file read through serde (TOML, JSON): a swap of two neighbours counts as
    /// one edit (`raduis` -> `radius`), and a one-letter key gets a guess when one is
    /// that close (`a` -> `A`).
    Keys,
}

/// The candidate closest to `name` by edit distance, if it is close enough to be a
/// plausible typo: at most a third of the name's length, at least 1, and less than the
/// whole name (no guess for a one-letter name). Of equally close candidates, the first
/// in alphabetical order. [`closest_by`] with [`Typos::Names`].
///
/// ```
/// use htn_lang::did_you_mean::closest;
/// assert_eq!(closest("poss", ["pos", "heading", "speed"]), Some("pos"));
/// assert_eq!(closest(":object", [":objects", ":init"]), Some(":objects"));
/// assert_eq!(closest("xyz", ["pos", "heading"]), None);
/// ```
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    closest_by(name, candidates, Typos::Names)
}

/// The candidate closest to `name`, typos measured as `typos` says; see [`closest`].
///
/// ```
/// use htn_lang::did_you_mean::{Typos, closest_by};
/// assert_eq!(closest_by("nmae", ["name", "radius"], Typos::Keys), Some("name"));
/// assert_eq!(closest_by("nmae", ["name", "radius"], Typos::Names), None);
/// ```
pub fn closest_by<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
    typos: Typos,
) -> Option<&'a str> {
    let len = name.chars().count();
    if len > MAX_LEN {
        return None;
    }
    let limit = (len / 3).max(1);
    let distance = match typos {
        Typos::Names => strsim::levenshtein,
        Typos::Keys => strsim::damerau_levenshtein,
    };
    candidates
        .into_iter()
        // The distance is at least the difference in length.
        .filter(|c| c.len().abs_diff(name.len()) <= limit * 4 && c.chars().count().abs_diff(len) <= limit)
        .map(|c| (distance(name, c), c))
        .filter(|&(d, _)| d <= limit && (d < len || typos == Typos::Keys))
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
