//! Handles over caller-owned storage, and every conversion of a C pointer into a Rust
//! reference: the only unsafe code of the crate is here.
//!
//! A handle's storage ([`WavesliceSurge`] …) is a C struct of `uint64_t` words, as large as
//! the formula of [`crate::sizes`]. An open call writes a [`Slot`] into it: a tag word that
//! names the kind and whether the open succeeded, the last failure, and the animator. Every
//! later call reads the tag first, through a raw pointer, and makes a reference to the slot
//! only when the tag is its kind's: storage that was never opened, or was opened as another
//! kind, is refused with `WAVESLICE_STATUS_NOT_OPEN` without reading anything else.
//!
//! What the caller guarantees (the header says it too): a storage pointer points to a whole
//! storage struct of the kind the function names; an input or output pointer points to as many
//! entries as the length passed beside it says; the blob stays in place, unchanged, as long
//! as a handle opened on it is used; a handle is not used from two threads at once. Everything
//! else is checked: NULL, alignment, lengths, overlaps between a call's buffers, the storage
//! size at open.

use core::mem::{MaybeUninit, align_of, offset_of, size_of};

use crate::sizes::{
    WAVESLICE_DISTURBANCE_STORAGE_WORDS, WAVESLICE_RIPPLE_STORAGE_WORDS, WAVESLICE_SPLASHES_STORAGE_WORDS,
    WAVESLICE_SURGE_STORAGE_WORDS, WAVESLICE_WHIRLPOOL_STORAGE_WORDS,
};
use crate::status::{ApiError, Failure, WavesliceStatus};

/// Storage of a surge handle: declare one (static, global or on the stack) and open it with
/// `waveslice_surge_open`. Its size is `WAVESLICE_SURGE_STORAGE_SIZE` rounded up to 8 bytes.
/// Storage never opened is refused (`WAVESLICE_STATUS_NOT_OPEN`) by a tag word the open call
/// writes; zeroed storage (as static storage is) can never carry one.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WavesliceSurge {
    opaque: [u64; WAVESLICE_SURGE_STORAGE_WORDS],
}

/// Storage of a ripple handle (`waveslice_ripple_open`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WavesliceRipple {
    opaque: [u64; WAVESLICE_RIPPLE_STORAGE_WORDS],
}

/// Storage of a whirlpool handle (`waveslice_whirlpool_open`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WavesliceWhirlpool {
    opaque: [u64; WAVESLICE_WHIRLPOOL_STORAGE_WORDS],
}

/// Storage of an artificial splash store (`waveslice_splashes_open`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WavesliceSplashes {
    opaque: [u64; WAVESLICE_SPLASHES_STORAGE_WORDS],
}

/// Storage of a disturbance layer (`waveslice_disturbance_open`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WavesliceDisturbance {
    opaque: [u64; WAVESLICE_DISTURBANCE_STORAGE_WORDS],
}

macro_rules! zeroed {
    ($($storage:ident),*) => {$(
        impl $storage {
            /// Storage of zeros (not open), for Rust callers; C declares the struct.
            pub const fn zeroed() -> $storage {
                $storage { opaque: [0; _] }
            }
        }
    )*};
}
zeroed!(WavesliceSurge, WavesliceRipple, WavesliceWhirlpool, WavesliceSplashes, WavesliceDisturbance);

/// One kind of handle: its storage type, the value it holds and its tags.
pub(crate) trait Kind {
    /// The C storage struct.
    type Storage;
    /// What an open handle holds.
    type Value;
    /// `"surge"`, `"ripple"`, `"whirlpool"` or `"splashes"` (as in the function names).
    const NAME: &'static str;
    /// The kind's byte in the tag word.
    const CODE: u32;
    /// The tag of an open handle.
    const OPEN: u32 = 0x5753_0000 | Self::CODE << 8 | 0x4F;
    /// The tag of storage whose open call failed (its last failure says why).
    const FAILED: u32 = 0x5753_0000 | Self::CODE << 8 | 0x46;
    /// The slot fits the storage, at the storage's alignment (checked where the kind is used).
    const FITS: () = assert!(
        size_of::<Slot<Self::Value>>() <= size_of::<Self::Storage>()
            && align_of::<Slot<Self::Value>>() <= align_of::<Self::Storage>(),
        "a handle's slot does not fit its storage: raise the formula in sizes.rs"
    );
}

/// What an open call writes into a handle's storage.
#[repr(C)]
#[derive(Debug)]
pub(crate) struct Slot<V> {
    /// [`Kind::OPEN`] or [`Kind::FAILED`] of the kind that wrote it (anything else: not open).
    tag: u32,
    /// The last call's failure, if the last call failed.
    pub(crate) last: Option<Failure>,
    /// The animator, initialised when `tag` is the open tag.
    value: MaybeUninit<V>,
}

/// The slot's tag word (the first field of the `repr(C)` slot).
fn tag_of<V>(slot: *mut Slot<V>) -> *mut u32 {
    slot.cast()
}

/// The slot's last failure (`wrapping_add` computes the address without a claim on it).
fn last_of<V>(slot: *mut Slot<V>) -> *mut Option<Failure> {
    slot.cast::<u8>().wrapping_add(offset_of!(Slot<V>, last)).cast()
}

/// The bytes a handle of kind `K` uses of its storage.
pub(crate) const fn slot_size<K: Kind>() -> usize {
    size_of::<Slot<K::Value>>()
}

/// An address range, to refuse buffers that overlap.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Region {
    start: usize,
    end: usize,
    name: &'static str,
}

impl Region {
    /// `count` values of `T` at `ptr` (saturating at the end of the address space).
    pub(crate) fn of<T>(ptr: *const T, count: usize, name: &'static str) -> Region {
        let start = ptr as usize;
        Region { start, end: start.saturating_add(count.saturating_mul(size_of::<T>())), name }
    }

    /// Fails if the two ranges share a byte.
    pub(crate) fn disjoint(self, other: Region) -> Result<(), ApiError> {
        if self.start < other.end && other.start < self.end {
            return Err(ApiError::Overlap { first: self.name, second: other.name });
        }
        Ok(())
    }
}

/// Checks the pointer of a storage: not NULL, aligned.
fn check_storage<S>(storage: *const S) -> Result<(), ApiError> {
    check_pointer(storage, 1, 1, "storage")
}

/// Writes `failure` as the last failure of an open or failed slot.
///
/// # Safety
/// `slot` points to a slot whose tag is one of `K`'s.
unsafe fn record<K: Kind>(slot: *mut Slot<K::Value>, failure: Failure) {
    // SAFETY: the slot's tag is K's (the caller's contract), so the slot lies in a storage of
    // K's size, which holds it (`Kind::FITS`), and `last` was initialised by the open call.
    unsafe { last_of(slot).write(Some(failure)) };
}

/// Opens a handle of kind `K` in `storage` with the value `build` makes. A storage that is
/// NULL, misaligned or of another size is refused as it is; any later failure (a NULL blob,
/// the core refusing it) is recorded in the storage, whose later calls then return
/// `WAVESLICE_STATUS_NOT_OPEN`, and `waveslice_*_last_error_message` tells why.
///
/// # Safety
/// Unless NULL, `storage` points to `storage_size` writable bytes.
pub(crate) unsafe fn open<K: Kind>(
    storage: *mut K::Storage,
    storage_size: usize,
    build: impl FnOnce(Region) -> Result<K::Value, Failure>,
) -> WavesliceStatus {
    let () = K::FITS;
    if let Err(e) = check_storage(storage) {
        return Failure::Api(e).status();
    }
    if storage_size != size_of::<K::Storage>() {
        return Failure::Api(ApiError::StorageSize { needed: size_of::<K::Storage>(), got: storage_size })
            .status();
    }
    let slot = storage.cast::<Slot<K::Value>>();
    match build(Region::of(storage, 1, "storage")) {
        Ok(value) => {
            // SAFETY: `storage` is aligned and `storage_size` bytes long, the size of K's
            // storage (checked above), which holds a slot (`Kind::FITS`).
            unsafe { slot.write(Slot { tag: K::OPEN, last: None, value: MaybeUninit::new(value) }) };
            WavesliceStatus::Ok
        }
        Err(failure) => {
            // SAFETY: as above; the value stays uninitialised, which the failed tag says.
            unsafe { tag_of(slot).write(K::FAILED) };
            // SAFETY: the tag just written is K's.
            unsafe { record::<K>(slot, failure) };
            failure.status()
        }
    }
}

/// The slot in `storage` if it is one of kind `K` (open or failed).
///
/// # Safety
/// Unless NULL, `storage` points to a whole storage struct of kind `K`.
unsafe fn slot_of<K: Kind>(storage: *const K::Storage) -> Result<*mut Slot<K::Value>, Failure> {
    check_storage(storage)?;
    let slot = storage.cast::<Slot<K::Value>>().cast_mut();
    // SAFETY: `storage` is aligned and holds a whole storage struct (the caller's contract),
    // whose first word any bit pattern may fill.
    let tag = unsafe { tag_of(slot).read() };
    if tag != K::OPEN && tag != K::FAILED {
        return Err(Failure::Api(ApiError::NotOpen { kind: K::NAME }));
    }
    Ok(slot)
}

/// Runs `f` on the value of the open handle in `storage` (with the storage's address range,
/// for the overlap checks of its buffers) and records its failure.
///
/// # Safety
/// Unless NULL, `storage` points to a whole storage struct of kind `K`, which nothing else
/// uses during the call.
pub(crate) unsafe fn call<K: Kind>(
    storage: *mut K::Storage,
    f: impl FnOnce(&mut K::Value, Region) -> Result<(), Failure>,
) -> WavesliceStatus {
    // SAFETY: the caller's contract.
    let slot = match unsafe { slot_of::<K>(storage) } {
        Ok(slot) => slot,
        Err(failure) => return failure.status(),
    };
    // SAFETY: the tag is K's: the slot was written whole by `open` (`last` is initialised in
    // both states), and nothing else uses it during the call (the caller's contract).
    let slot = unsafe { &mut *slot };
    if slot.tag != K::OPEN {
        return Failure::Api(ApiError::NotOpen { kind: K::NAME }).status();
    }
    // SAFETY: the open tag says `open` initialised the value.
    let value = unsafe { slot.value.assume_init_mut() };
    match f(value, Region::of(storage, 1, "storage")) {
        Ok(()) => WavesliceStatus::Ok,
        Err(failure) => {
            slot.last = Some(failure);
            failure.status()
        }
    }
}

/// The value of the open handle in `storage`, shared, with its storage's address range.
///
/// # Safety
/// Unless NULL, `storage` points to a whole storage struct of kind `K`, which nothing
/// writes during the lifetime `'s`.
pub(crate) unsafe fn value_ref<'s, K: Kind>(
    storage: *const K::Storage,
) -> Result<(&'s K::Value, Region), Failure> {
    // SAFETY: the caller's contract.
    let slot = unsafe { slot_of::<K>(storage) }?;
    // SAFETY: the tag is K's, so `open` wrote the slot whole; nothing writes it during 's.
    let slot = unsafe { &*slot };
    if slot.tag != K::OPEN {
        return Err(Failure::Api(ApiError::NotOpen { kind: K::NAME }));
    }
    // SAFETY: the open tag says `open` initialised the value.
    Ok((unsafe { slot.value.assume_init_ref() }, Region::of(storage, 1, "storage")))
}

/// The last failure recorded in `storage` (`None` after a call that succeeded the first
/// time), or why `storage` has none: NULL, misaligned, not open.
///
/// # Safety
/// Unless NULL, `storage` points to a whole storage struct of kind `K`.
pub(crate) unsafe fn last_failure<K: Kind>(storage: *const K::Storage) -> Option<Failure> {
    // SAFETY: the caller's contract.
    match unsafe { slot_of::<K>(storage) } {
        // SAFETY: the tag is K's: `last` was initialised by `open`.
        Ok(slot) => unsafe { last_of(slot).read() },
        Err(failure) => Some(failure),
    }
}

/// `count` entries at `ptr`, to read: not NULL, aligned, and the caller's `len` holds them.
///
/// # Safety
/// Unless NULL, `ptr` points to `len` initialised values of `T` that nothing writes during
/// `'a`.
pub(crate) unsafe fn in_slice<'a, T>(
    ptr: *const T,
    len: usize,
    count: usize,
    argument: &'static str,
) -> Result<&'a [T], ApiError> {
    check_pointer(ptr, len, count, argument)?;
    // SAFETY: `ptr` is not NULL, aligned, and points to `len >= count` values of T that
    // nothing writes during 'a (the caller's contract).
    Ok(unsafe { core::slice::from_raw_parts(ptr, count) })
}

/// `count` entries at `ptr`, to write: not NULL, aligned, the caller's `len` holds them, and
/// they overlap none of `avoid` (the handle's storage, the call's other outputs).
///
/// # Safety
/// Unless NULL, `ptr` points to `len` writable values of `T` (any bits: `T` is a plain
/// integer or a struct of them) that nothing else uses during `'a`.
pub(crate) unsafe fn out_slice<'a, T>(
    ptr: *mut T,
    len: usize,
    count: usize,
    argument: &'static str,
    avoid: &[Region],
) -> Result<&'a mut [T], ApiError> {
    check_pointer(ptr, len, count, argument)?;
    let region = Region::of(ptr, count, argument);
    for other in avoid {
        other.disjoint(region)?;
    }
    // SAFETY: `ptr` is not NULL, aligned, points to `len >= count` writable values of T that
    // nothing else uses during 'a (the caller's contract) and lies outside the storage.
    Ok(unsafe { core::slice::from_raw_parts_mut(ptr, count) })
}

/// One value at `ptr`, to write (see [`out_slice`]).
///
/// # Safety
/// As [`out_slice`] with one entry.
pub(crate) unsafe fn out_value<'a, T>(
    ptr: *mut T,
    argument: &'static str,
    avoid: &[Region],
) -> Result<&'a mut T, ApiError> {
    // SAFETY: the caller's contract.
    let slice = unsafe { out_slice(ptr, 1, 1, argument, avoid) }?;
    slice.first_mut().ok_or(ApiError::NullPointer { argument })
}

/// [`out_value`] for an optional output: NULL is `None`.
///
/// # Safety
/// As [`out_value`].
pub(crate) unsafe fn optional_out<'a, T>(
    ptr: *mut T,
    argument: &'static str,
    avoid: &[Region],
) -> Result<Option<&'a mut T>, ApiError> {
    if ptr.is_null() {
        return Ok(None);
    }
    // SAFETY: the caller's contract.
    unsafe { out_value(ptr, argument, avoid) }.map(Some)
}

/// One value at `ptr`, to read (see [`in_slice`]).
///
/// # Safety
/// As [`in_slice`] with one entry.
pub(crate) unsafe fn in_value<'a, T>(ptr: *const T, argument: &'static str) -> Result<&'a T, ApiError> {
    // SAFETY: the caller's contract.
    let slice = unsafe { in_slice(ptr, 1, 1, argument) }?;
    slice.first().ok_or(ApiError::NullPointer { argument })
}

/// The blob bytes of an open call, which must stay in place and unchanged while the handle
/// is used (the `'static` of the animators' borrow is the caller's promise).
///
/// # Safety
/// Unless NULL, `blob` points to `len` bytes that stay valid and unchanged as long as the
/// handle opened on them is used.
pub(crate) unsafe fn blob_bytes(
    blob: *const u8,
    len: usize,
    storage: Region,
) -> Result<&'static [u8], ApiError> {
    storage.disjoint(Region::of(blob, len, "blob"))?;
    // SAFETY: the caller's contract (and the bytes lie outside the storage the handle writes).
    unsafe { in_slice(blob, len, len, "blob") }
}

/// NULL and alignment of `ptr`, and `len >= count`.
fn check_pointer<T>(ptr: *const T, len: usize, count: usize, argument: &'static str) -> Result<(), ApiError> {
    if ptr.is_null() {
        return Err(ApiError::NullPointer { argument });
    }
    if !ptr.is_aligned() {
        return Err(ApiError::Misaligned { argument, align: align_of::<T>() });
    }
    if len < count {
        return Err(ApiError::BufferTooShort { argument, needed: count, got: len });
    }
    Ok(())
}
