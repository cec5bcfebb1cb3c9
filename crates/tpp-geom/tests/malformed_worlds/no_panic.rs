//! No panic on any input.

use super::support::*;

mod never_panics {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Cutting, repeating or replacing a slice of a valid world gives a world or a one-line error.
        #[test]
        fn mutated_worlds(start in 0usize..BASE.len(), len in 0usize..40, insert in "[\\[\\]a-z0-9=\".,\\n -]{0,12}") {
            let start = (0..=start).rev().find(|&i| BASE.is_char_boundary(i)).unwrap_or(0);
            let end = (start + len).min(BASE.len());
            let end = (end..=BASE.len()).find(|&i| BASE.is_char_boundary(i)).unwrap_or(BASE.len());
            let text = format!("{}{}{}", &BASE[..start], insert, &BASE[end..]);
            if let Err(e) = parse(&text) {
                let m = e.to_string();
                prop_assert!(m.starts_with("world.toml"), "{}", m);
                prop_assert!(!m.contains('\n'), "{}", m);
            }
        }

        /// Arbitrary numbers in every numeric field.
        #[test]
        fn any_numbers(x in proptest::num::f64::ANY, k in any::<i64>()) {
            let lit = if x.is_nan() { "nan".to_string() } else if x.is_infinite() { format!("{}inf", if x > 0.0 { "+" } else { "-" }) } else { format!("{x:?}") };
            for field in ["radius = 0.5", "speed = 1.0", "w_a = 1.0", "resolution = 0.5", "eta_a = 0.03", "radius = 3.0"] {
                let key = field.split(" = ").next().unwrap();
                let _ = parse(&with(field, &format!("{key} = {lit}")));
                let _ = parse(&with(field, &format!("{key} = {k}")));
            }
            let _ = parse(&with("seed = 7", &format!("seed = {k}")));
            let _ = parse(&with("seed = 7", &format!("seed = {lit}")));
            let _ = parse(&with("at = [5.0, 5.0]", &format!("at = [{lit}, {k}]")));
        }
    }
}
