//! [`export_fmu!`](crate::export_fmu): the `fmi2*` symbols of one FMU.

/// Emit every `fmi2*` symbol of FMI 2.0 Co-Simulation (common functions + CS functions) for a type
/// implementing [`Model`]. Each symbol is checked at compile time against the header typedef.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        /// The exported `fmi2*` symbols (public so in-process tests can call them directly).
        pub mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use $crate::abi::*;
            use $crate::export as x;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::os::raw::c_char { x::c_ptr(x::TYPES_PLATFORM) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::os::raw::c_char { x::c_ptr(x::VERSION) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(name: fmi2String, ty: fmi2Type, guid: fmi2String, res: fmi2String, f: *const fmi2CallbackFunctions, vis: fmi2Boolean, log: fmi2Boolean) -> fmi2Component {
                // SAFETY: the arguments come from the host per FMI 2.0, the contract of x::instantiate.
                unsafe { x::instantiate::<M>(name, ty, guid, res, f, vis, log) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: c is null or an instance of ours not yet freed (the host's FMI 2.0 contract).
                unsafe { x::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(c: fmi2Component, td: fmi2Boolean, tol: fmi2Real, t0: fmi2Real, sd: fmi2Boolean, t1: fmi2Real) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::setup_experiment::<M>(c, td, tol, t0, sd, t1) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::enter_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Integer) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Boolean) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2String) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::set_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::set_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::set_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::set_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte, n: usize) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::serialize_fmu_state::<M>(c, s, b, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, b: *const fmi2Byte, n: usize, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::deserialize_fmu_state::<M>(c, b, n, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(c: fmi2Component, _u: *const fmi2ValueReference, _nu: usize, _k: *const fmi2ValueReference, _nk: usize, _dk: *const fmi2Real, _du: *mut fmi2Real) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_directional_derivative::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, o: *const fmi2Integer, v: *const fmi2Real) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::set_real_input_derivatives::<M>(c, vr, n, o, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *mut fmi2Real) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_real_output_derivatives::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, nsp: fmi2Boolean) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::do_step::<M>(c, t, h, nsp) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::cancel_step::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_real_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2Integer) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_integer_status::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_boolean_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2String) -> fmi2Status {
                // SAFETY: the host calls with the arguments FMI 2.0 prescribes, which is the contract
                // of the implementation called.
                unsafe { x::get_string_status::<M>(c) }
            }

            /// The modelDescription.xml of this FMU as a NUL-terminated string that lives as long as
            /// the library is loaded. Not part of FMI: `cargo xtask fmu` loads the built library
            /// and writes the FMU's modelDescription.xml from this, and the FMU's own
            /// `committed_model_description_is_current` test compares it with the committed file.
            #[no_mangle]
            pub extern "C" fn riser_cosim_model_description_xml() -> *const ::std::os::raw::c_char {
                x::model_info::<M>().xml.as_ptr()
            }

            /// The interface tests every FMU of the project shares (emitted into its unit tests).
            #[cfg(test)]
            mod interface {
                use super::M;
                use $crate::Model;

                /// The committed modelDescription/<id>.xml is the public interface: it must equal
                /// what the code generates (`cargo xtask fmu` refreshes it). Test FMUs have none.
                #[test]
                fn committed_model_description_is_current() {
                    let md = M::model_description();
                    let id = md.co_simulation.as_ref().map(|c| c.model_identifier.clone()).expect("a Co-Simulation FMU");
                    let krate = ::std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
                    if !$crate::package::is_published_fmu_crate(krate) {
                        return; // a test FMU (under tests/): no committed description
                    }
                    let path = krate.join("..").join("modelDescription").join(format!("{id}.xml"));
                    let committed = ::std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}; run `cargo xtask fmu`", path.display()));
                    assert!(committed == md.to_xml(), "{} is stale: run `cargo xtask fmu` and commit it", path.display());
                }

                /// The description passes the semantic checks, reads back as written, and is the
                /// one the exported symbol hands out.
                #[test]
                fn model_description_passes_checks_and_reads_back() {
                    let md = M::model_description();
                    assert!(md.check().is_empty(), "{:?}", md.check());
                    assert_eq!($crate::ModelDescription::from_xml(&md.to_xml()).unwrap(), md);
                    // SAFETY: the symbol returns a pointer to a NUL-terminated string that lives as long as the process.
                    let xml = unsafe { ::std::ffi::CStr::from_ptr(super::riser_cosim_model_description_xml()) };
                    assert_eq!(xml.to_str().unwrap(), md.to_xml());
                }
            }

            // Compile-time signature checks against the header typedefs.
            const _: fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform;
            const _: fmi2GetVersionTYPE = fmi2GetVersion;
            const _: fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging;
            const _: fmi2InstantiateTYPE = fmi2Instantiate;
            const _: fmi2FreeInstanceTYPE = fmi2FreeInstance;
            const _: fmi2SetupExperimentTYPE = fmi2SetupExperiment;
            const _: fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode;
            const _: fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode;
            const _: fmi2TerminateTYPE = fmi2Terminate;
            const _: fmi2ResetTYPE = fmi2Reset;
            const _: fmi2GetRealTYPE = fmi2GetReal;
            const _: fmi2GetIntegerTYPE = fmi2GetInteger;
            const _: fmi2GetBooleanTYPE = fmi2GetBoolean;
            const _: fmi2GetStringTYPE = fmi2GetString;
            const _: fmi2SetRealTYPE = fmi2SetReal;
            const _: fmi2SetIntegerTYPE = fmi2SetInteger;
            const _: fmi2SetBooleanTYPE = fmi2SetBoolean;
            const _: fmi2SetStringTYPE = fmi2SetString;
            const _: fmi2GetFMUstateTYPE = fmi2GetFMUstate;
            const _: fmi2SetFMUstateTYPE = fmi2SetFMUstate;
            const _: fmi2FreeFMUstateTYPE = fmi2FreeFMUstate;
            const _: fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize;
            const _: fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate;
            const _: fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate;
            const _: fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative;
            const _: fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives;
            const _: fmi2GetRealOutputDerivativesTYPE = fmi2GetRealOutputDerivatives;
            const _: fmi2DoStepTYPE = fmi2DoStep;
            const _: fmi2CancelStepTYPE = fmi2CancelStep;
            const _: fmi2GetStatusTYPE = fmi2GetStatus;
            const _: fmi2GetRealStatusTYPE = fmi2GetRealStatus;
            const _: fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus;
            const _: fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus;
            const _: fmi2GetStringStatusTYPE = fmi2GetStringStatus;
        }
    };
}

