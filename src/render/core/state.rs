//! What passes keep, by type, so that no central struct names them: a pass's long-lived
//! pipelines ([`Pipelines`], one build per variant key, made on first use and kept by the
//! renderer's [`PipelineStore`]) and its per-frame resources ([`PassResources`], made by the
//! pass when a frame first needs them and kept with the frame's shared resources until their
//! key changes).

use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::hash::Hash;
use std::sync::{Arc, Mutex};

use anyhow::Result;

use crate::render::Renderer;

/// A pass's long-lived half: its layouts and pipelines for one key.
pub(crate) trait Pipelines: Any + wgpu::WasmNotSendSync + Sized {
    /// What tells one build from another: a shader variant, a target format, or `()` for a
    /// pass built once.
    type Key: Clone + Eq + Hash + wgpu::WasmNotSendSync + 'static;
    /// Builds the pipelines of `key` on `r`'s device (asking `r` for another pass's where they
    /// share its layouts); an error where the device cannot.
    fn build(r: &Renderer, key: &Self::Key) -> Result<Self>;
}

/// A value the stores hold: anything a pass keeps, downcast back by its type.
trait Stored: Any + wgpu::WasmNotSendSync {
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
    fn into_any(self: Box<Self>) -> Box<dyn Any>;
}

impl<T: Any + wgpu::WasmNotSendSync> Stored for T {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
    fn into_any(self: Box<Self>) -> Box<dyn Any> {
        self
    }
}

/// Every pass's pipelines, by type and key, built on first use (the renderer's).
#[derive(Default)]
pub(crate) struct PipelineStore {
    built: Mutex<HashMap<TypeId, Box<dyn Stored>>>,
}

impl PipelineStore {
    /// `P`'s pipelines for `key`, built for `r` the first time they are asked for (outside the
    /// lock, so a build may ask for another pass's).
    pub fn get<P: Pipelines>(&self, r: &Renderer, key: P::Key) -> Result<Arc<P>> {
        if let Some(p) = self.find::<P>(&key) {
            return Ok(p);
        }
        let made = Arc::new(P::build(r, &key)?);
        let mut built = self.built.lock().unwrap_or_else(|e| e.into_inner());
        let by_key = built
            .entry(TypeId::of::<P>())
            .or_insert_with(|| Box::new(HashMap::<P::Key, Arc<P>>::new()));
        // The entry itself, not its box (a box is a `Stored` too).
        let by_key = (**by_key)
            .as_any_mut()
            .downcast_mut::<HashMap<P::Key, Arc<P>>>()
            .expect("a store entry holds its own type's map");
        Ok(by_key.entry(key).or_insert(made).clone())
    }

    fn find<P: Pipelines>(&self, key: &P::Key) -> Option<Arc<P>> {
        let built = self.built.lock().unwrap_or_else(|e| e.into_inner());
        let entry = built.get(&TypeId::of::<P>())?;
        (**entry)
            .as_any()
            .downcast_ref::<HashMap<P::Key, Arc<P>>>()?
            .get(key)
            .cloned()
    }
}

/// A frame's resources that one pass owns (its bind groups, and the textures and buffers no
/// other pass reads), by type. They live as long as the frame's shared resources: a frame of
/// another key makes new ones, and replacing a shared buffer drops them all
/// ([`PassResources::clear`]) so that no bind group outlives what it binds.
#[derive(Default)]
pub(crate) struct PassResources {
    held: HashMap<TypeId, Box<dyn Stored>>,
}

impl PassResources {
    /// The pass's `T`, if it made one.
    pub fn get<T: Any + wgpu::WasmNotSendSync>(&self) -> Option<&T> {
        let held = self.held.get(&TypeId::of::<T>())?;
        (**held).as_any().downcast_ref()
    }

    /// The pass's `T`, made by `make` the first time (an error from `make` keeps nothing).
    pub fn get_or_try_insert_with<T: Any + wgpu::WasmNotSendSync>(
        &mut self,
        make: impl FnOnce() -> Result<T>,
    ) -> Result<&mut T> {
        let held = match self.held.entry(TypeId::of::<T>()) {
            std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::hash_map::Entry::Vacant(e) => e.insert(Box::new(make()?)),
        };
        Ok((**held)
            .as_any_mut()
            .downcast_mut()
            .expect("an entry holds its own type"))
    }

    /// Takes the pass's `T` out (to use it beside the shared resources); [`PassResources::put`]
    /// gives it back.
    pub fn take<T: Any + wgpu::WasmNotSendSync>(&mut self) -> Option<T> {
        let held = self.held.remove(&TypeId::of::<T>())?;
        held.into_any().downcast().ok().map(|b| *b)
    }

    /// Keeps `value` for the frames after this one.
    pub fn put<T: Any + wgpu::WasmNotSendSync>(&mut self, value: T) {
        self.held.insert(TypeId::of::<T>(), Box::new(value));
    }

    /// Drops every pass's resources (a shared buffer they bind was replaced).
    pub fn clear(&mut self) {
        self.held.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU32, Ordering};

    /// A pass whose build counts itself and fails on key 0.
    struct Counted(u32);
    static BUILDS: AtomicU32 = AtomicU32::new(0);

    impl Pipelines for Counted {
        type Key = u32;
        fn build(_: &Renderer, key: &u32) -> Result<Self> {
            BUILDS.fetch_add(1, Ordering::Relaxed);
            anyhow::ensure!(*key != 0, "no pipelines for key 0");
            Ok(Counted(*key))
        }
    }

    #[test]
    fn pipelines_are_built_once_per_key_and_a_failed_build_keeps_nothing() {
        let r = Renderer::from_gpu(crate::gpu::Gpu::new().expect("a GPU adapter"));
        let a = r.pipelines::<Counted>(7).unwrap();
        let b = r.pipelines::<Counted>(7).unwrap();
        assert!(Arc::ptr_eq(&a, &b), "the same key gives the same pipelines");
        let c = r.pipelines::<Counted>(8).unwrap();
        assert_eq!((a.0, c.0), (7, 8));
        assert_eq!(BUILDS.load(Ordering::Relaxed), 2);
        for _ in 0..2 {
            assert!(r.pipelines::<Counted>(0).is_err());
        }
        assert_eq!(
            BUILDS.load(Ordering::Relaxed),
            4,
            "a failed build is tried again"
        );
    }

    #[test]
    fn pass_resources_are_kept_by_type() {
        let mut own = PassResources::default();
        assert!(own.get::<u32>().is_none());
        let failed: Result<&mut u32> = own.get_or_try_insert_with(|| anyhow::bail!("no"));
        assert!(failed.is_err());
        assert!(own.get::<u32>().is_none(), "a failed make keeps nothing");
        *own.get_or_try_insert_with(|| Ok(1u32)).unwrap() += 1;
        assert_eq!(*own.get_or_try_insert_with(|| Ok(10u32)).unwrap(), 2);
        own.put(String::from("kept"));
        assert_eq!(own.take::<String>().as_deref(), Some("kept"));
        assert!(own.take::<String>().is_none());
        assert_eq!(own.get::<u32>(), Some(&2));
        own.clear();
        assert!(own.get::<u32>().is_none());
    }
}
