//! Did-you-mean hints for reader errors. serde reports an unknown key as
//! ``unknown field `sped`, expected one of `name`, `radius`, ...`` (TOML adds the line,
//! column and the offending line); [`did_you_mean`] finds the known key closest to the
//! typo, so a reader can say `did you mean `speed`?` as well.

use htn_lang::did_you_mean::Typos;

/// `did you mean `KEY`?` for the first unknown field or variant named in a serde error
/// message, when one of the keys it lists is a plausible typo of it (edit distance with
/// transpositions at most a third of the name, at least 1); `None` otherwise.
///
/// ```
/// use geo_planner::hint::did_you_mean;
/// let msg = "unknown field `obstacels`, expected one of `bounds`, `obstacles`, `robots`, `places`";
/// assert_eq!(did_you_mean(msg).as_deref(), Some("did you mean `obstacles`?"));
/// assert_eq!(did_you_mean("unknown field `zzz`, expected `name` or `vertices`"), None);
/// ```
pub fn did_you_mean(message: &str) -> Option<String> {
    let rest = ["unknown field `", "unknown variant `"]
        .iter()
        .filter_map(|p| message.find(p).map(|i| &message[i + p.len()..]))
        .next()?;
    let end = rest.find('`')?;
    let name = &rest[..end];
    let expected = rest[end + 1..].strip_prefix(", expected ")?.lines().next()?;
    let keys = expected.split('`').skip(1).step_by(2);
    htn_lang::did_you_mean::closest_by(name, keys, Typos::Keys)
        .map(|known| format!("did you mean `{known}`?"))
}

/// A TOML reader's error as the toml crate words it (line, column, the offending line),
/// with a did-you-mean appended for an unknown key.
pub fn toml_message(e: &toml::de::Error) -> String {
    let text = e.to_string();
    let text = text.trim_end();
    match did_you_mean(text) {
        Some(h) => format!("{text}; {h}"),
        None => text.to_string(),
    }
}

/// A JSON reader's error as `line L, column C: message` (serde_json puts the position
/// last), with a did-you-mean appended for an unknown key.
pub fn json_message(e: &serde_json::Error) -> String {
    let text = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let what = text.strip_suffix(&suffix).unwrap_or(&text);
    let hint = did_you_mean(what).map(|h| format!("; {h}")).unwrap_or_default();
    if e.line() == 0 {
        format!("{what}{hint}")
    } else {
        format!("line {}, column {}: {what}{hint}", e.line(), e.column())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_and_non_typos() {
        let fields = ", expected one of `name`, `radius`, `max_speed`, `turn_rate`, `start`";
        for (typo, meant) in [("turn_rte", "turn_rate"), ("raduis", "radius"), ("Name", "name")] {
            let msg = format!("unknown field `{typo}`{fields}");
            assert_eq!(did_you_mean(&msg), Some(format!("did you mean `{meant}`?")), "{typo}");
        }
        assert_eq!(did_you_mean(&format!("unknown field `colour`{fields}")), None);
        assert_eq!(
            did_you_mean("unknown variant `pont`, expected `point` or `zone`").as_deref(),
            Some("did you mean `point`?")
        );
        assert_eq!(did_you_mean("missing field `bounds`"), None);
    }
}
