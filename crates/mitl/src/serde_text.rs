//! Serde support (feature `serde`): a [`Formula`] as its text (the syntax of
//! [`crate::parse()`], written by its canonical printer, [`crate::print`])
//! and a [`Semantics`] as its name (`"weak"`, `"strict"`), as scenario files
//! and the `--batch` lines of `marmot check` write them.

use serde::de::{Deserialize, Deserializer, Error as _};
use serde::ser::{Serialize, Serializer};

use crate::formula::Formula;
use crate::semantics::Semantics;

impl Serialize for Formula {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Formula {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Formula, D::Error> {
        let text = String::deserialize(d)?;
        crate::parse::parse(&text).map_err(|e| D::Error::custom(format!("`{text}`: {e}")))
    }
}

impl Serialize for Semantics {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Semantics {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Semantics, D::Error> {
        String::deserialize(d)?.parse().map_err(D::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_formula_and_its_semantics_write_as_text_and_read_back() {
        let text = "G (red -> G[0,3/2] !red) && p U[1,2] q";
        let f: Formula = serde_json::from_value(serde_json::json!(text)).expect("a formula");
        let written = serde_json::to_value(&f).expect("writes");
        assert_eq!(
            serde_json::from_value::<Formula>(written).expect("reads"),
            f
        );
        let s: Semantics = serde_json::from_str("\"strict\"").expect("a semantics");
        assert_eq!(s, Semantics::Strict);
        assert_eq!(serde_json::to_string(&s).expect("writes"), "\"strict\"");
        let bad = serde_json::from_str::<Formula>("\"G (p\"").expect_err("unclosed");
        assert!(bad.to_string().contains("`G (p`"), "{bad}");
        let bad = serde_json::from_str::<Semantics>("\"loose\"").expect_err("unknown");
        assert!(bad.to_string().contains("`loose`"), "{bad}");
    }
}
