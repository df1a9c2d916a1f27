//! How a scene's objects are named: each entry's apart from the earlier ones', Blender's way.

use super::ModelSource;

/// Names each entry's objects apart from earlier entries': a name an earlier entry (the
/// model first, then the `[[object]]`s) took gets `.001`, `.002`, ... as Blender numbers
/// names, while one entry's parts keep theirs (a node split by its materials' styles is one
/// object to Cryptomatte).
pub(super) fn unique_names(
    model: &mut crate::scene::OwnStyle,
    others: &mut [crate::scene::SceneObject],
    entry_of: &[usize],
) {
    let mut taken: std::collections::HashMap<String, usize> = Default::default();
    taken.insert(model.name.clone(), 0);
    let mut renamed: std::collections::HashMap<(usize, String), String> = Default::default();
    for (o, &entry) in others.iter_mut().zip(entry_of) {
        let name = &mut o.own.name;
        if let Some(new) = renamed.get(&(entry, name.clone())) {
            *name = new.clone();
            continue;
        }
        let old = name.clone();
        let mut n = 0;
        while taken.get(name.as_str()).is_some_and(|&e| e != entry) {
            n += 1;
            *name = format!("{old}.{n:03}");
        }
        taken.insert(name.clone(), entry);
        renamed.insert((entry, old), name.clone());
    }
}

/// An object's name: its node's `name`, else its model's stem.
pub(super) fn part_name(name: &str, model: &ModelSource) -> String {
    if name.is_empty() {
        model.stem()
    } else {
        name.to_string()
    }
}
