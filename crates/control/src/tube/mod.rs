//! Offline tube design: the feedback gain, tube radius and tightened sets of Sections 4.2-4.3, App. D and App. E.
