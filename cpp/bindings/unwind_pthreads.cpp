// Only in the pthread module (ZSWEEP_WASM_THREADS). Emscripten 3.1.6 (Debian)
// with -pthread -fwasm-exceptions: the compiler's landing pads write their
// data to a plain global __wasm_lpad_context, but the prebuilt
// libunwind-mt-except declares it thread_local, so the personality function
// reads another copy and no typed catch matches (only catch (...)): bad_alloc
// would come back as Internal, not OutOfMemory. This is that library's
// Unwind-wasm.c (LLVM, Apache-2.0 WITH LLVM-exception) with the plain global
// the compiler uses; it defines every symbol of that archive member, so the
// linker does not pull the member in. The one context is shared by all
// threads: two threads unwinding at the same instant would race (the core
// throws only when an allocation fails).
#include <unwind.h>

#include <cstdint>

extern "C" {

_Unwind_Reason_Code __gxx_personality_wasm0(int version, _Unwind_Action actions, uint64_t exceptionClass,
                                            _Unwind_Exception* unwind_exception, _Unwind_Context* context);

struct _Unwind_LandingPadContext {
  uintptr_t lpad_index;  // in: landing pad index
  uintptr_t lsda;        // in: LSDA address
  uintptr_t selector;    // out: computed by the personality function
};

_Unwind_LandingPadContext __wasm_lpad_context;

_Unwind_Reason_Code _Unwind_CallPersonality(void* exception_ptr) {
  auto* exception_object = static_cast<_Unwind_Exception*>(exception_ptr);
  __wasm_lpad_context.selector = 0;
  // Wasm has no two-phase unwinding: only the cleanup phase.
  return __gxx_personality_wasm0(1, _UA_CLEANUP_PHASE, exception_object->exception_class, exception_object,
                                 reinterpret_cast<_Unwind_Context*>(&__wasm_lpad_context));
}

_Unwind_Reason_Code _Unwind_RaiseException(_Unwind_Exception* exception_object) {
  __builtin_wasm_throw(0, exception_object);
}

void _Unwind_DeleteException(_Unwind_Exception* exception_object) {
  if (exception_object->exception_cleanup != nullptr)
    (*exception_object->exception_cleanup)(_URC_FOREIGN_EXCEPTION_CAUGHT, exception_object);
}

// Signatures as clang's <unwind.h> declares them (all i32 in wasm32, as libunwind's).
void _Unwind_SetGR(_Unwind_Context* context, int index, _Unwind_Word value) {
  // Only the selector (index 1 in the personality function) is set this way.
  if (index != 1) return;
  reinterpret_cast<_Unwind_LandingPadContext*>(context)->selector = value;
}

_Unwind_Word _Unwind_GetIP(_Unwind_Context* context) {
  // Used as a 1-based index after decrementing by 1.
  return reinterpret_cast<_Unwind_LandingPadContext*>(context)->lpad_index + 2;
}

void _Unwind_SetIP(_Unwind_Context*, _Unwind_Word) {}

void* _Unwind_GetLanguageSpecificData(_Unwind_Context* context) {
  return reinterpret_cast<void*>(reinterpret_cast<_Unwind_LandingPadContext*>(context)->lsda);
}

_Unwind_Ptr _Unwind_GetRegionStart(_Unwind_Context*) { return 0; }

}  // extern "C"
